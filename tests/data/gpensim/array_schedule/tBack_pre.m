function [fire, transition] = tBack_pre(transition)
global global_info
fire = 0;
if ~isempty(global_info.back) && current_time() >= global_info.back(end)
    global_info.back(end) = [];
    fire = 1;
end
