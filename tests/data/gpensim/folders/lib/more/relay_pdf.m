% an inter-modular connector: arcs between the other DEFs' places
function [png] = relay_pdf()
png.PN_name = 'Relay';
png.set_of_Ps = {};
png.set_of_Ts = {'tRelay'};
png.set_of_As = {'pB', 'tRelay', 1, 'tRelay', 'pC', 1};
