% GPenSIM resource MAX_CAP: dyn.re = {'R', 1, 2} lets the one instance of R be used twice
% in all.  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 10;
pns = pnstruct('chain_pdf');
dyn.ft = {'t1', 1, 't2', 1};
dyn.re = {'R', 1, 2};
dyn.m0 = {'p1', 5};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
