function [png] = chain_pdf()
png.PN_name = 'chain';
png.set_of_Ps = {'p1', 'p2', 'p3'};
png.set_of_Ts = {'t1', 't2'};
png.set_of_As = {'p1', 't1', 1, 't1', 'p2', 1, 'p2', 't2', 1, 't2', 'p3', 1};
