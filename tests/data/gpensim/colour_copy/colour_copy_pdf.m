function [png] = colour_copy_pdf()
png.PN_name = 'colour_copy';
png.set_of_Ps = {'pSrcA', 'pSrcB', 'pSrcX', 'pQ', 'pTag', 'pOut', 'pX', 'pDone'};
png.set_of_Ts = {'tGenA', 'tGenB', 'tGenX', 'tMove', 'tAnyX', 'tPlain'};
png.set_of_As = {'pSrcA', 'tGenA', 1, 'tGenA', 'pQ', 1, 'pSrcB', 'tGenB', 1, 'tGenB', 'pQ', 1, ...
                 'pSrcX', 'tGenX', 1, 'tGenX', 'pTag', 1, 'pQ', 'tMove', 1, 'pTag', 'tMove', 1, ...
                 'tMove', 'pOut', 1, 'pOut', 'tAnyX', 1, 'tAnyX', 'pX', 1, 'pOut', 'tPlain', 1, 'tPlain', 'pDone', 1};
