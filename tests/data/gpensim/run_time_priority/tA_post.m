function [fire, transition] = tA_post(transition)
priordec('tA', 3);
priorinc('tC');
fire = 1;
