% break and continue in loops a processor runs: tA fires while pIn holds neither 3 nor 5 tokens
% (continue skips the rest of the body), tB counts pIn's tokens up to 10 and stops counting at the
% first k above it (break), and fires while there are at least 3.  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 12;
pns = pnstruct('loop_jumps_pdf');
dyn.m0 = {'pIn', 6};
dyn.ft = {'tA', 1, 'tB', 1.5, 'tC', 2};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
