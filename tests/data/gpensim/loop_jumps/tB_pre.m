function [fire, transition] = tB_pre(transition)
n = 0;
for k = 1:10
    if k > ntokens('pIn')
        break;
    end
    n = n + 1;
end
fire = n >= 3;
