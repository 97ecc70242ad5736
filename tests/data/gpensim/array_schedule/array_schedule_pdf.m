function [png] = array_schedule_pdf()
png.PN_name = 'Array schedule';
png.set_of_Ps = {'pIn', 'pGo', 'pBack'};
png.set_of_Ts = {'tGo', 'tBack'};
png.set_of_As = {'pIn', 'tGo', 1, 'tGo', 'pGo', 1, 'pIn', 'tBack', 1, 'tBack', 'pBack', 1};
