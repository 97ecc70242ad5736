function [fire, transition] = tInit_pre(transition)
% the next colour of the shuffled list
global global_info
i = mod(global_info.k, 4) + 1;
global_info.k = global_info.k + 1;
transition.new_color = global_info.cr(i);
fire = 1;
