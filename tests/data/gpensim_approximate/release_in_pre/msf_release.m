% release('t1') in t2's pre-processor gives back the resource t1 took, as soon as t2's
% pre-processor runs.  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 10;
pns = pnstruct('chain_pdf');
dyn.m0 = {'p1', 3};
dyn.ft = {'t1', 1, 't2', 1};
dyn.ip = {'t1', 1};   % t1 is visited first: without priorities GPenSIM's order is random
dyn.re = {'R', 1, inf};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
