function [fire, transition] = tGenA_pre(transition)
transition.new_color = 'a';
fire = 1;
