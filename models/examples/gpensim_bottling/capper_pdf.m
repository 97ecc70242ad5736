% DEF of the capper: one bottle at a time gets a cap; caps are refilled
function [png] = capper_pdf()
png.PN_name = 'Capper';
png.set_of_Ps = {'pCapQ', 'pCapperIdle', 'pCaps', 'pCapped'};
png.set_of_Ts = {'tCap', 'tRefill'};
png.set_of_As = {'pCapQ', 'tCap', 1, 'pCapperIdle', 'tCap', 1, 'pCaps', 'tCap', 1, ...
                 'tCap', 'pCapped', 1, 'tCap', 'pCapperIdle', 1, ...
                 'tRefill', 'pCaps', 2};
png.set_of_Ports = {'tCap'};
