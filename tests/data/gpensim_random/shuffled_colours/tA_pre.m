function [fire, transition] = tA_pre(transition)
tok = tokenEXColor('pQ', 1, 'A');
transition.selected_tokens = tok;
fire = tok;
