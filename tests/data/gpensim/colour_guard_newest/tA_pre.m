function [fire, transition] = tA_pre(transition)
tokID = tokenAnyColor('pQ', 1, {'a'});
fire = tokID;
