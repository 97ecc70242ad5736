function [fire, transition] = tGo_pre(transition)
global global_info
if isempty(global_info.times)
    fire = 0;
    return
end
t = global_info.times(1);
if lt(current_time(), t)
    fire = 0; return
end
if ge(length(global_info.times), 2)
    global_info.times = global_info.times(2:end);
else
    global_info.times = [];
end
fire = 1;
