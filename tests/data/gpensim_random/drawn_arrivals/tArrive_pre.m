function [fire, transition] = tArrive_pre(transition)
% the next visitor arrives once the clock passes its drawn time (the last of the descending times)
global global_info
if current_time() > global_info.ARRIVE(end)
    global_info.ARRIVE(end) = [];
    fire = 1;
else
    fire = 0;
end
