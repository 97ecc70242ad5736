% Processor files: COMMON_PRE/COMMON_POST dispatching on transition.name, a
% specific tX_pre, global_info as counters and as a state machine (a string),
% ntokens, current_time and timesfired.  (pnc test model, GPenSIM v10)
clear all; clc;
global global_info
global_info.STOP_AT = 60;
global_info.made = 0;          % parts made so far
global_info.limit = 6;         % never changed: a constant
global_info.oven = 'cold';     % 'cold' -> 'hot' -> 'cold' ...
global_info.heat = 0.5;        % a fixed-point pigeon hole

pns = pnstruct('bakery_pdf');
dyn.m0 = {'pDough', 8, 'pOven', 1};
dyn.ft = {'tBake', 3, 'tHeat', 2, 'tCool', 1.5, 'allothers', 1};
dyn.ip = {'tBake', 2, 'tHeat', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
