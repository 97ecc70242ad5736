% equal priorities: GPenSIM starts them in sorted name order (tA tZ ta tb) and completes equal times last-in first-out (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 20;
pns = pnstruct('tie_pdf');
dyn.m0 = {'pIn', 6};
dyn.ft = {'allothers', 1};
dyn.ip = {'tb', 1, 'tZ', 1, 'tA', 1, 'ta', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
