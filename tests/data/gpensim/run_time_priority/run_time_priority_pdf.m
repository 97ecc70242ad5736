function [png] = run_time_priority_pdf()
png.PN_name = 'Run-time priorities';
png.set_of_Ps = {'pIn', 'pR', 'pA', 'pB', 'pC'};
png.set_of_Ts = {'tA', 'tB', 'tC'};
png.set_of_As = {'pIn', 'tA', 1, 'pR', 'tA', 1, 'tA', 'pR', 1, 'tA', 'pA', 1, ...
                 'pIn', 'tB', 1, 'pR', 'tB', 1, 'tB', 'pR', 1, 'tB', 'pB', 1, ...
                 'pIn', 'tC', 1, 'pR', 'tC', 1, 'tC', 'pR', 1, 'tC', 'pC', 1};
