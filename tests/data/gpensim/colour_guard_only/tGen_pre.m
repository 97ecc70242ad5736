function [fire, transition] = tGen_pre(transition)
transition.new_color = 'a';
fire = 1;
