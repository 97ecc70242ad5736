function [png] = tie_pdf()
png.PN_name = 'tie';
png.set_of_Ps = {'pIn', 'pOut'};
png.set_of_Ts = {'tb', 'tZ', 'tA', 'ta'};
png.set_of_As = {'pIn','tb',1, 'pIn','tZ',1, 'pIn','tA',1, 'pIn','ta',1, ...
                 'tb','pOut',1, 'tZ','pOut',1, 'tA','pOut',1, 'ta','pOut',1};
