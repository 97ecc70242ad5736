% DEF of the conveyor between the modules (an inter-modular connector)
function [png] = conveyor_pdf()
png.PN_name = 'Conveyor';
png.set_of_Ps = {};
png.set_of_Ts = {'tConvey'};
png.set_of_As = {'pFilled', 'tConvey', 1, 'tConvey', 'pCapQ', 1};
