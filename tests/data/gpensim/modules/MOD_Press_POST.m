function [] = MOD_Press_POST(transition)
global global_info
if strcmp(transition.name, 'tPress')
    global_info.pressed = global_info.pressed + 1;
end
