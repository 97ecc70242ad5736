% equal completion times: the completion queue order of add_to_events_queue with priorities (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 3;
pns = pnstruct('order_pdf');
dyn.m0 = {'pIn', 5};
dyn.ft = {'allothers', 1};
dyn.ip = {'t1', 1, 't2', 3, 't3', 2, 't4', 3, 't5', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
