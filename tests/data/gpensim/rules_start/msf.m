% START_AT and STOP_AT as [h m s], a firing time as [h m s] (pnc test model, GPenSIM v10)
global global_info
global_info.START_AT = [0 0 10];
global_info.STOP_AT = [0 0 14];
pns = pnstruct('allo_pdf');
dyn.m0 = {'p1', 1};
dyn.ft = {'t1', [0 0 1], 't2', 0.5};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
