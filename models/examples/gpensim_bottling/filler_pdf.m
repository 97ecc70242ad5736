% DEF of the filler: bottles come in, are filled, and leave for the conveyor
function [png] = filler_pdf()
png.PN_name = 'Filler';
png.set_of_Ps = {'pEmpty', 'pFillQ', 'pFilled'};
png.set_of_Ts = {'tFeed', 'tFill'};
png.set_of_As = {'pEmpty', 'tFeed', 1, 'tFeed', 'pFillQ', 1, ...
                 'pFillQ', 'tFill', 1, 'tFill', 'pFilled', 1};
png.set_of_Ports = {'tFeed'};
