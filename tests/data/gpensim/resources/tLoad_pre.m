function [fire, transition] = tLoad_pre(transition)
% a robot loads a part
granted = requestSR({'Robot', 1});
fire = granted;
