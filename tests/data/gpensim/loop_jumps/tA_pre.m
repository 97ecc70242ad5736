function [fire, transition] = tA_pre(transition)
fire = 1;
for k = [3 5]
    if ntokens('pIn') ~= k
        continue;
    end
    fire = 0;
end
