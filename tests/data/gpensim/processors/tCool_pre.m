function [fire, transition] = tCool_pre(transition)
% cooling waits while more than 3 breads are on the shelf, and stops after 5 coolings
global global_info
if ntokens('pShelf') > 3
    fire = 0;
elseif timesfired('tCool') >= 5
    fire = false;
else
    fire = 1;
end
