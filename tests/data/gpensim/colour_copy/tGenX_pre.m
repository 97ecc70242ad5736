function [fire, transition] = tGenX_pre(transition)
transition.new_color = 'x';
fire = 1;
