function [fire, transition] = COMMON_PRE(transition)
% GPenSIM runs this for tMove (in no module) and for the ports tPressIn,
% tPressOut and tPaintIn, never for tPress or tPaint
global global_info
fire = 1;
if strcmp(transition.name, 'tPress')
    fire = 0;                        % never reached: tPress is inside a module
elseif strcmp(transition.name, 'tPaintIn')
    fire = global_info.open;
end
