function [fire, transition] = tAnyX_pre(transition)
tokID = tokenAnyColor('pOut', 1, {'x'});
transition.selected_tokens = tokID;
fire = tokID;
