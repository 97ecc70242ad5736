% GPenSIM modules: DEFs with set_of_Ports (transition ports), MOD_<name>_PRE/POST,
% COMMON_PRE/POST (which run only for transitions in no module and for ports),
% and an inter-modular connector DEF.  (pnc test model, GPenSIM v10)
clear all; clc;
global global_info
global_info.STOP_AT = 40;
global_info.pressed = 0;     % MOD_Press_POST counts the pressings
global_info.moved = 0;       % COMMON_POST counts the moves and the port firings
global_info.open = true;     % COMMON_PRE lets parts into the paint shop while open

pns = pnstruct({'press_pdf', 'paint_pdf', 'link_pdf'});
dyn.m0 = {'pStock', 6};
dyn.ft = {'tPress', 2, 'tPaint', 3, 'tMove', 1, 'allothers', 0.5};
dyn.ip = {'tPressIn', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
