function [fire, transition] = tLift_pre(transition)
% the crane and a robot lift the part together; they stay until it is unloaded
granted = requestSR({'Crane', 1, 'Robot', 1});
if granted
    fire = 1;
else
    fire = 0;
end
