function [png] = random_pdf()
png.PN_name = 'Random';
png.set_of_Ps = {'pA', 'pQ', 'pB'};
png.set_of_Ts = {'tWork', 'tWait', 'tServe'};
png.set_of_As = {'pA', 'tWork', 1, 'tWork', 'pA', 1, 'tWork', 'pB', 1, ...
                 'pQ', 'tWait', 1, 'tWait', 'pQ', 1, ...
                 'pB', 'tServe', 1};
