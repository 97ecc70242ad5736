function [fire, transition] = t2_pre(transition)
release('t1'); fire = 1;
