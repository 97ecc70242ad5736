function [png] = colour_values_pdf()
png.PN_name = 'colour_values';
png.set_of_Ps = {'pSrc', 'pQ', 'pDone', 'pBeta', 'pNever'};
png.set_of_Ts = {'tGen', 'tWork', 'tDone', 'tBeta', 'tNever'};
png.set_of_As = {'pSrc', 'tGen', 1, 'tGen', 'pQ', 1, 'pQ', 'tWork', 1, 'tWork', 'pQ', 1, ...
                 'pQ', 'tDone', 1, 'tDone', 'pDone', 1, 'pQ', 'tBeta', 1, 'tBeta', 'pBeta', 1, ...
                 'pQ', 'tNever', 1, 'tNever', 'pNever', 1};
