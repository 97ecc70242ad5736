function [fire, transition] = COMMON_PRE(transition)
% runs for the ports (tFeed, tCap) and for tConvey, which is in no module
global global_info
switch transition.name
    case 'tFeed'
        % feed bottles only while the order is not done
        fire = strcmp(global_info.line, 'running');
    case 'tConvey'
        % the conveyor holds BUFFER bottles
        fire = lt(ntokens('pCapQ'), global_info.BUFFER);
    otherwise
        fire = 1;
end
