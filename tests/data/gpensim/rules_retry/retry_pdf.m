function [png] = retry_pdf()
png.set_of_Ps = {'pX', 'pY', 'pA', 'pB'};
png.set_of_Ts = {'tA', 'tB'};
png.set_of_As = {'pX','tA',1, 'tA','pA',1, 'pY','tB',1, 'tB','pB',1};
png.set_of_Is = {'pX','tB',1};
