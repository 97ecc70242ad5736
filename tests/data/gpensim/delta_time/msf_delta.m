% DELTA_TIME sets GPenSIM's clock step; without STOP_AT the run ends after MAX_LOOP loops
% (pnc test model, GPenSIM v10)
clear all; clc;
global global_info
global_info.DELTA_TIME = 0.75;
global_info.MAX_LOOP = 60;
pns = pnstruct('cycle_pdf');
dyn.m0 = {'p1', 1};
dyn.ft = {'t1', 1, 't2', 0.5};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
