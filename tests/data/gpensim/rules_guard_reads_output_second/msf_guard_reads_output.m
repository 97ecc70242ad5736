% t1's guard reads its own output place pOut, which t2 empties.  Without priorities GPenSIM
% visits the enabled transitions in random order (randomgen), so t1 restarts at 1 or at 1.25;
% here dyn.ip fixes the order: t1 is visited first: its guard fails while pOut holds t1's token, t2 takes it, and t1 waits for the next loop, one clock step later (t1@1.25).  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 6;
pns = pnstruct('guard_reads_output_pdf');
dyn.m0 = {'pIn', 5};
dyn.ft = {'t1', 1, 't2', 2};
dyn.ip = {'t1', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
