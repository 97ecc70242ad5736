function [fire, transition] = MOD_Press_PRE(transition)
% the press presses at most 4 parts
global global_info
fire = 1;
if strcmp(transition.name, 'tPress')
    fire = global_info.pressed < 4;
end
