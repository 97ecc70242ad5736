% fire = tokID without transition.selected_tokens: the colour selection still guards the
% firing (tB never fires: no token is 'b').  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 10;
pns = pnstruct('net_pdf');
dyn.m0 = {'pStart', 2};
dyn.ft = {'tGen', 1, 'tA', 1, 'tB', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
