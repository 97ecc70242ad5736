function [png] = clock_pdf()
png.set_of_Ps = {'pA', 'pB', 'pC'};
png.set_of_Ts = {'tFast', 'tSlow'};
png.set_of_As = {'pA','tFast',1, 'tFast','pB',1, 'pB','tSlow',1, 'tSlow','pA',1, 'tSlow','pC',1};
