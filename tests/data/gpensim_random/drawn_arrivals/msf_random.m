% arrival times drawn by the main file before the run, popped in time order (Romssa Arena's pattern),
% for pnc's statistical check (bench/gpensim_random.py): 20 visitors, N(10, 3) each, a gate of 0.5
global global_info
global_info.STOP_AT = 12;
global_info.DELTA_TIME = 0.25;
global_info.ARRIVE = sort(normrnd(10, 3, [1, 20]), 'descend');
pns = pnstruct('arrivals_pdf');
dyn.m0 = {'pOut', 20};
dyn.ft = {'tArrive', 0.25, 'tGate', 0.5};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
