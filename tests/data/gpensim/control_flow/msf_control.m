% DEF files with if/else, switch and for loops on global_info (pnc test model, GPenSIM v10)
clear all; clc;
global global_info
global_info.STOP_AT = 30;
global_info.LINES = 3;          % the DEF makes one line per station
global_info.WITH_QC = true;     % and a quality check only when asked
global_info.MODE = 'fast';

pns = pnstruct({'line_pdf'});
dyn.m0 = {'pRaw', 4};
if strcmp(global_info.MODE, 'fast')
    dyn.ft = {'tQC', 0.5, 'allothers', 1};
else
    dyn.ft = {'tQC', 2, 'allothers', 3};
end
dyn.ip = {'tStation1', 3, 'tStation2', 2};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
