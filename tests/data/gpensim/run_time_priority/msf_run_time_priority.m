% Priorities changed at run time: tA, tB and tC compete for one token of pR; each completion
% changes the priorities (priorinc, priordec, and get_priority then priorset, the value read once
% and written twice), so the next loop starts another one.  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 14;
pns = pnstruct('run_time_priority_pdf');
dyn.m0 = {'pIn', 12, 'pR', 1};
dyn.ft = {'tA', 1, 'tB', 1, 'tC', 1};
dyn.ip = {'tA', 3, 'tB', 2, 'tC', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
