function [png] = shuffle_pdf()
png.PN_name = 'Shuffle';
png.set_of_Ps = {'pStart', 'pQ', 'pA', 'pO'};
png.set_of_Ts = {'tInit', 'tA', 'tOther'};
png.set_of_As = {'pStart', 'tInit', 1, 'tInit', 'pQ', 1, 'pQ', 'tA', 1, 'tA', 'pA', 1, 'pQ', 'tOther', 1, ...
                 'tOther', 'pO', 1};
