function [fire, transition] = t1_pre(transition)
fire = requestSR({'R', 1});
