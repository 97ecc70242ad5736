% without STOP_AT a run ends after MAX_LOOP loops, idle ones included (pnc test model, GPenSIM v10)
global global_info
global_info.MAX_LOOP = 30;
pns = pnstruct('allo_pdf');
dyn.m0 = {'p1', 1};
dyn.ft = {'t1', 1, 't2', 0.5};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
