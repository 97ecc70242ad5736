function [png] = cycle_pdf()
png.PN_name = 'Cycle';
png.set_of_Ps = {'p1', 'p2', 'pCount'};
png.set_of_Ts = {'t1', 't2'};
png.set_of_As = {'p1', 't1', 1, 't1', 'p2', 1, 'p2', 't2', 1, 't2', 'p1', 1, 't2', 'pCount', 1};
