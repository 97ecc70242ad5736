% global_info arrays of times that processors shorten: tGo fires at each time of `times`, taking
% the first (X = X(2:end), then X = []); tBack at each time of `back` from its end (X(end) = []),
% both until their array is empty (isempty, length).  (pnc test model, GPenSIM v10)
global global_info
global_info.STOP_AT = 20;
global_info.times = [0 2.5 6 9];
global_info.back = [7 5 1.5];
pns = pnstruct('array_schedule_pdf');
dyn.m0 = {'pIn', 10};
dyn.ft = {'tGo', 1, 'tBack', 0.5};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
