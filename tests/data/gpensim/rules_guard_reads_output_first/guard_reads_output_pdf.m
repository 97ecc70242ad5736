function [png] = guard_reads_output_pdf()
png.PN_name = 'Guard reads its output';
png.set_of_Ps = {'pIn', 'pOut', 'pDone'};
png.set_of_Ts = {'t1', 't2'};
png.set_of_As = {'pIn', 't1', 1, 't1', 'pOut', 1, 'pOut', 't2', 1, 't2', 'pDone', 1};
