% random firing times and a random guard, for pnc's statistical check (bench/gpensim_random.py)
global global_info
global_info.STOP_AT = 60;
global_info.P = 3;
pns = pnstruct('random_pdf');
dyn.m0 = {'pA', 1, 'pQ', 1};
dyn.ft = {'tWork', 'unifrnd(1, 3)', 'tWait', 1, 'tServe', 'exprnd(2)', 'allothers', 0.5};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
