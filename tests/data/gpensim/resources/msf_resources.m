% GPenSIM resources: dyn.re, requestSR in pre-processors, release() in a
% post-processor, and release('tLift') releasing another transition's
% resources.  (pnc test model, GPenSIM v10)
clear all; clc;
global global_info
global_info.STOP_AT = 30;

pns = pnstruct('cell_pdf');
dyn.m0 = {'pParts', 5};
dyn.ft = {'tLoad', 2, 'tLift', 3, 'tUnload', 1, 'tInspect', 1.5};
dyn.ip = {'tLift', 2, 'tLoad', 1};
dyn.re = {'Robot', 2, inf, 'Crane', 1, inf};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
