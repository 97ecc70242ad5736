% MSF of a small print shop: jobs queue for two printers that share one
% paper tray refilled by an operator.  (pnc example: GPenSIM input.)
% Expected verdicts: bounded (pQueue <= 3 by the inhibitor), deadlock-free,
% live, reversible.
clear all; clc;
global global_info
global_info.STOP_AT = 40;

png = pnstruct({'jobs_pdf', 'printers_pdf'});

dyn.m0 = {'pClient', 1, 'pPrinter1', 1, 'pPrinter2', 1, 'pPaper', 2};
dyn.ft = {'tSubmit', 1, 'tPrint1', 3, 'tPrint2', 4, ...
          'allothers', 0.5};
dyn.ip = {'tPrint1', 1};

pni = initialdynamics(png, dyn);
sim = gpensim(pni);
prnss(sim);
