function [png] = arrivals_pdf()
png.PN_name = 'Arrivals';
png.set_of_Ps = {'pOut', 'pQueue', 'pIn'};
png.set_of_Ts = {'tArrive', 'tGate'};
png.set_of_As = {'pOut', 'tArrive', 1, 'tArrive', 'pQueue', 1, 'pQueue', 'tGate', 1, 'tGate', 'pIn', 1};
