% 'allothers' (any case) also replaces an explicit firing time of 0 (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 9;
pns = pnstruct('allo_pdf');
dyn.m0 = {'p1', 1};
dyn.ft = {'t1', 0, 'ALLothers', 2};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
