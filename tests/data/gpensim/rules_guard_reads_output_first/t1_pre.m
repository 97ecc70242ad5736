function [fire, transition] = t1_pre(transition)
fire = ntokens('pOut') < 1;
