% fire = tokID without transition.selected_tokens: the colour selection guards the firing, and
% the firing then takes the newest token of pQ, whatever its colour.  pQ holds an 'a' and a 'b'
% when the first key comes: tA (which wants an 'a') takes the 'b', so at the second key the 'a'
% is still there and tA fires again.  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 12;
pns = pnstruct('guard_newest_pdf');
dyn.m0 = {'pStartA', 1, 'pStartB', 1, 'pKeys', 2};
dyn.ft = {'tGenA', 1, 'tGenB', 2, 'tKey', 3, 'tA', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
