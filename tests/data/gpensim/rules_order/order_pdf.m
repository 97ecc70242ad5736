function [png] = order_pdf()
png.set_of_Ps = {'pIn', 'pOut'};
png.set_of_Ts = {'t1', 't2', 't3', 't4', 't5'};
png.set_of_As = {'pIn','t1',1, 'pIn','t2',1, 'pIn','t3',1, 'pIn','t4',1, 'pIn','t5',1, ...
                 't1','pOut',1, 't2','pOut',1, 't3','pOut',1, 't4','pOut',1, 't5','pOut',1};
