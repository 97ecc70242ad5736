function [png] = source_pdf()
png.PN_name = 'Source';
png.set_of_Ps = {'pA', 'pB'};
png.set_of_Ts = {'tSend'};
png.set_of_As = {'pA', 'tSend', 1, 'tSend', 'pB', 1};
