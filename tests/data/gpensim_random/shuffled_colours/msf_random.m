% a colour list shuffled by the main file and handed out in turn (sbthepotato/DAT530-Project-22H's pattern):
% whatever the order, two tokens are 'A', so tA fires twice and tOther twice in every run
global global_info
global_info.STOP_AT = 20;
colours = {'A', 'B', 'C', 'A'};
global_info.cr = colours(randperm(numel(colours)));
global_info.k = 0;
pns = pnstruct('shuffle_pdf');
dyn.m0 = {'pStart', 4};
dyn.ft = {'allothers', 1};
pni = initialdynamics(pns, dyn);
sim = gpensim(pni);
