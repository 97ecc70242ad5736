function [png] = paint_pdf()
png.PN_name = 'Paint';
png.set_of_Ps = {'pPaintIn', 'pPaintQ', 'pPainted'};
png.set_of_Ts = {'tPaintIn', 'tPaint'};
png.set_of_As = {'pPaintIn', 'tPaintIn', 1, 'tPaintIn', 'pPaintQ', 1, ...
                 'pPaintQ', 'tPaint', 1, 'tPaint', 'pPainted', 1};
png.set_of_Ports = {'tPaintIn'};
