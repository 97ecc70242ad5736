% a transition enabled during a loop (tB, once tA took pX) is tried in the next loop, one clock step later (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 10;
pns = pnstruct('retry_pdf');
dyn.m0 = {'pX', 1, 'pY', 1};
dyn.ft = {'tA', 1, 'tB', 1};
dyn.ip = {'tA', 2, 'tB', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
