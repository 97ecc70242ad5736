function [png] = guard_newest_pdf()
png.PN_name = 'guard_newest';
png.set_of_Ps = {'pStartA', 'pStartB', 'pKeys', 'pKey', 'pQ', 'pA'};
png.set_of_Ts = {'tGenA', 'tGenB', 'tKey', 'tA'};
png.set_of_As = {'pStartA', 'tGenA', 1, 'tGenA', 'pQ', 1, 'pStartB', 'tGenB', 1, 'tGenB', 'pQ', 1, ...
                 'pKeys', 'tKey', 1, 'tKey', 'pKey', 1, 'pQ', 'tA', 1, 'pKey', 'tA', 1, 'tA', 'pA', 1};
