% completion queue order with different firing times and priorities (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 3;
pns = pnstruct('order_pdf');
dyn.m0 = {'pIn', 5};
dyn.ft = {'t1', 1, 't2', 0.5, 't3', 1, 't4', 0.5, 't5', 1};
dyn.ip = {'t1', 1, 't2', 0, 't3', 5, 't4', 3, 't5', 2};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
