% DEF: clients submit print jobs while fewer than 3 wait
function [png] = jobs_pdf()
png.PN_name = 'Print jobs';
png.set_of_Ps = {'pClient', 'pQueue'};
png.set_of_Ts = {'tSubmit'};
png.set_of_As = {'pClient', 'tSubmit', 1, 'tSubmit', 'pClient', 1, ...
                 'tSubmit', 'pQueue', 1};
png.set_of_Is = {'pQueue', 'tSubmit', 3};
png.set_of_Ports = {'tSubmit'};   % GPenSIM's ports are transitions
