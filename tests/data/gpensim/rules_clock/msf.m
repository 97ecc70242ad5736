% the clock advances by a quarter of the smallest firing time, summed in doubles (1.7 + 1.3 completes at 3.05) (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 12;
pns = pnstruct('clock_pdf');
dyn.m0 = {'pA', 1};
dyn.ft = {'tFast', 0.2, 'tSlow', 1.3};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
