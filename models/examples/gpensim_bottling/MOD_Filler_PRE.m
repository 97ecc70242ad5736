function [fire, transition] = MOD_Filler_PRE(transition)
% filling needs the operator; the first half of the order is sparkling water
fire = 1;
if strcmp(transition.name, 'tFill')
    fire = requestSR({'Operator', 1});
    if ntokens('pEmpty') >= 6
        transition.new_color = 'sparkling';
    else
        transition.new_color = 'still';
    end
end
