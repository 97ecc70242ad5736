% MSF of a small bottling line: a filler and a capper (two GPenSIM modules)
% joined by a conveyor, one operator shared as a GPenSIM resource, and the
% line's logic in processor files.  (pnc example: GPenSIM input; the
% migration guide docs/gpensim.md walks through it.)
clear all; clc;
global global_info
global_info.STOP_AT = [0 1 0];      % one minute
global_info.ORDER = 8;              % bottles to make
global_info.BUFFER = 3;             % the conveyor holds 3 bottles
global_info.produced = 0;           % counted by MOD_Capper_POST
global_info.line = 'running';       % 'running' until the order is done

pns = pnstruct({'filler_pdf', 'capper_pdf', 'conveyor_pdf'});

dyn.m0 = {'pEmpty', 12, 'pCaps', 3, 'pCapperIdle', 1};
dyn.ft = {'tFeed', 2, 'tFill', 2.5, 'tCap', 1.5, 'tCapSparkling', 2, 'tRefill', 4, 'allothers', 0.5};
dyn.ip = {'tCap', 2, 'tCapSparkling', 2, 'tConvey', 1};
dyn.re = {'Operator', 1, inf};

pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
prnss(sim);
plotp(sim, {'pFilled', 'pCapped'});
