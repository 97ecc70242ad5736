function [fire, transition] = tB_pre(transition)
tokID = tokenAnyColor('pQ', 1, {'b'});
fire = tokID;
