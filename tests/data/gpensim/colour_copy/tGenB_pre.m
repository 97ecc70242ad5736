function [fire, transition] = tGenB_pre(transition)
transition.new_color = 'b';
fire = 1;
