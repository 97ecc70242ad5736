% the connector between the two modules: not a module itself (no set_of_Ports)
function [png] = link_pdf()
png.PN_name = 'Link';
png.set_of_Ps = {};
png.set_of_Ts = {'tMove'};
png.set_of_As = {'pPressDone', 'tMove', 1, 'tMove', 'pPaintIn', 1};
