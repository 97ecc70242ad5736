function [] = tUnload_post(transition)
release('tLift');    % the crane and the robot that lifted the part are free again
