% MATLAB values GPenSIM accepts: any struct names, arithmetic, variables,
% global_info fields as weights and times, 1. and 2.0, [h m s] times, and
% decimals finer than 0.001.  (pnc test model, GPenSIM v10.)
clear all; clc;
global global_info
global_info.STOP_AT = [0 1 30];          % 1 min 30 s = 90
global_info.BATCH = 2;
global_info.SLOW = 30 * 2^3 / 100;       % 2.4

N = 3;
pns = pnstruct('two_pdf');

dynamic.m0 = {'pIn', N * 2, 'pTray', 1.};
dynamic.ft = {'tLoad', 1/2, 'tBake', global_info.SLOW, 'tCool', [0 0 2.0], ...
              'tPack', 0.0625};
dynamic.ip = {'tLoad', 2};
pni = initialdynamics(pns, dynamic);
sim = gpensim(pni);
