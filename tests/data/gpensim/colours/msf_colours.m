% Token colours through processors (pnc test model, GPenSIM v10)
clear all; clc;
global global_info
global_info.STOP_AT = 30;

pns = pnstruct('paint_pdf');
dyn.m0 = {'pIn', 6};
dyn.ft = {'tPaint', 1, 'tMerge', 2, 'allothers', 1.5};
dyn.ip = {'tSortRed', 2, 'tCheck', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
