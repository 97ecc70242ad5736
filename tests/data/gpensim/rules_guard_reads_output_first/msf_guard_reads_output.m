% t1's guard reads its own output place pOut, which t2 empties.  Without priorities GPenSIM
% visits the enabled transitions in random order (randomgen), so t1 restarts at 1 or at 1.25;
% here dyn.ip fixes the order: t2 is visited first: it takes pOut's token, and t1's guard then holds in the same loop (t1@1).  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 6;
pns = pnstruct('guard_reads_output_pdf');
dyn.m0 = {'pIn', 5};
dyn.ft = {'t1', 1, 't2', 2};
dyn.ip = {'t2', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
