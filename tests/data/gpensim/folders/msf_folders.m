% DEF files in sub-folders, found through addpath and genpath (pnc test model, GPenSIM v10)
clear all; clc;
global global_info
global_info.STOP_AT = 12;
addpath('defs');
addpath(genpath('lib'));
pns = pnstruct({'source_pdf', 'sink_pdf', 'relay_pdf'});
dyn.m0 = {'pA', 2};
dyn.ft = {'tRelay', 2, 'allothers', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
