function [fire, transition] = tOther_pre(transition)
tok = tokenWOAnyColor('pQ', 1, {'A'});
transition.selected_tokens = tok;
fire = tok;
