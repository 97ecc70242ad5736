function [fire, transition] = MOD_Filler_PRE(transition)
% filling needs the operator
fire = 1;
if strcmp(transition.name, 'tFill')
    fire = requestSR({'Operator', 1});
end
