function [fire, transition] = tC_post(transition)
priordec('tC', 2);
priorinc('tB', 2);
fire = 1;
