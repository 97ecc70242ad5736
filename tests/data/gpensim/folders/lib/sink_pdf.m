function [png] = sink_pdf()
png.PN_name = 'Sink';
png.set_of_Ps = {'pC', 'pD'};
png.set_of_Ts = {'tTake'};
png.set_of_As = {'pC', 'tTake', 1, 'tTake', 'pD', 1};
