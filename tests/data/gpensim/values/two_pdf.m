% a DEF whose struct is not called png
function [pns] = two_pdf()
global global_info
pns.PN_name = 'Bakery';
pns.set_of_Ps = {'pIn', 'pTray', 'pOven', 'pCooling', 'pDone'};
pns.set_of_Ts = {'tLoad', 'tBake', 'tCool', 'tPack'};
pns.set_of_As = {'pIn', 'tLoad', global_info.BATCH, 'pTray', 'tLoad', 1, 'tLoad', 'pOven', 1, ...
                 'pOven', 'tBake', 1, 'tBake', 'pCooling', global_info.BATCH, 'tBake', 'pTray', 1, ...
                 'pCooling', 'tCool', 1, 'tCool', 'pDone', 1, ...
                 'pDone', 'tPack', 2.0};
