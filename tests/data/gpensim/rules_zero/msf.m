% all firing times 0: the clock never advances; 200 loops (MAX_LOOP's default) (pnc test model, GPenSIM v10)
global global_info
pns = pnstruct('allo_pdf');
dyn.m0 = {'p1', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
