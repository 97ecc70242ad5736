function [fire, transition] = tRefill_pre(transition)
% the operator refills caps when fewer than 2 are left, at most 3 times
fire = and(lt(ntokens('pCaps'), 2), timesfired('tRefill') < 3);
if fire
    fire = requestSR({'Operator', 1});
end
