function [fire, transition] = tGen_pre(transition)
global global_info
if global_info.made == 1
    transition.new_color = {'beta', '0'};
else
    transition.new_color = {'alpha', '0'};
end
transition.override = 1;
fire = 1;
