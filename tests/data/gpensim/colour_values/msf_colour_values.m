% Token colours used as data: a positional record of strings.  tGen gives each job its kind and a
% count, {'alpha', '0'} or (the second) {'beta', '0'}; tWork reads the count back (str2num(colors{2})),
% raises it (num2str) and keeps the kind (colors{1}) until it reaches 2; tDone takes an alpha job
% whose count is 2 (strcmp on colors{1}), tBeta a beta one by its colour (tokenAnyColor), tNever
% wants a kind no job has.  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 20;
global_info.made = 0;
global_info.worked = 0;
pns = pnstruct('colour_values_pdf');
dyn.m0 = {'pSrc', 3};
dyn.ft = {'tGen', 1, 'tWork', 1, 'tDone', 0.5, 'tBeta', 0.5, 'tNever', 0.5};
dyn.ip = {'tDone', 2, 'tBeta', 2, 'tNever', 3};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
