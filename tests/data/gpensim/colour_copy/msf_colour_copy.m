% get_color read back and handed on: tMove copies the colours of the oldest token of pQ onto its
% output and overrides the rest, so the 'x' of the tag it also takes is lost; tAnyX never fires,
% tPlain takes both tokens.  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 10;
pns = pnstruct('colour_copy_pdf');
dyn.m0 = {'pSrcA', 1, 'pSrcB', 1, 'pSrcX', 2};
dyn.ft = {'tGenA', 1, 'tGenB', 2, 'tGenX', 0.5, 'tMove', 1, 'tAnyX', 1, 'tPlain', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
