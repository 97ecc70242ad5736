function [fire, transition] = tC_pre(transition)
fire = ntokens('pA') >= 1;
