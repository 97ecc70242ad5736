function [png] = loop_jumps_pdf()
png.PN_name = 'Loop jumps';
png.set_of_Ps = {'pIn', 'pA', 'pB'};
png.set_of_Ts = {'tA', 'tB', 'tC'};
png.set_of_As = {'pIn', 'tA', 1, 'tA', 'pA', 1, 'pIn', 'tB', 1, 'tB', 'pB', 1, 'pA', 'tC', 1, 'tC', 'pIn', 1};
