function [fire, transition] = tPlain_pre(transition)
tokID = tokenAnyColor('pOut', 1, {'a', 'b'});
transition.selected_tokens = tokID;
fire = tokID;
