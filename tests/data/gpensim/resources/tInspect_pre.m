function [fire, transition] = tInspect_pre(transition)
fire = requestSR({'Robot', 1});
