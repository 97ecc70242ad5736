function [] = MOD_Filler_POST(transition)
if strcmp(transition.name, 'tFill')
    release();      % the operator is free again
end
