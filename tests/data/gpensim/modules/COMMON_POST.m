function [] = COMMON_POST(transition)
global global_info
global_info.moved = global_info.moved + 1;
if global_info.moved >= 7
    global_info.open = false;
end
