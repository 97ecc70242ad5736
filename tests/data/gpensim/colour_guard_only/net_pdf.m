function [png] = net_pdf()
png.PN_name = 'net';
png.set_of_Ps = {'pStart', 'pQ', 'pA', 'pB'};
png.set_of_Ts = {'tGen', 'tA', 'tB'};
png.set_of_As = {'pStart', 'tGen', 1, 'tGen', 'pQ', 1, 'pQ', 'tA', 1, 'tA', 'pA', 1, 'pQ', 'tB', 1, 'tB', 'pB', 1};
