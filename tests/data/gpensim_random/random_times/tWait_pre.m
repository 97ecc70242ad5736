function [fire, transition] = tWait_pre(transition)
global global_info
v = randi([1, global_info.P]);
if v == 1
    fire = 1;
else
    fire = 0;
end
