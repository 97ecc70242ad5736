function [png] = press_pdf()
png.PN_name = 'Press';
png.set_of_Ps = {'pStock', 'pPressQ', 'pPressed', 'pPressDone'};
png.set_of_Ts = {'tPressIn', 'tPress', 'tPressOut'};
png.set_of_As = {'pStock', 'tPressIn', 1, 'tPressIn', 'pPressQ', 1, ...
                 'pPressQ', 'tPress', 1, 'tPress', 'pPressed', 1, ...
                 'pPressed', 'tPressOut', 1, 'tPressOut', 'pPressDone', 1};
png.set_of_Ports = {'tPressIn', 'tPressOut'};
