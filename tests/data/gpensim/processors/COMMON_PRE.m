function [fire, transition] = COMMON_PRE(transition)
global global_info
switch transition.name
    case 'tHeat'
        % heat only a cold oven, and only while parts are still to be made
        fire = strcmp(global_info.oven, 'cold') && (global_info.made < global_info.limit);
        if fire
            global_info.oven = 'hot';
            global_info.heat = global_info.heat + 0.25;
        end
    case 'tBake'
        fire = strcmp(global_info.oven, 'hot');
    case 'tSell'
        % sell only after 10 TU and while the shelf holds at least 2
        fire = ge(current_time(), 10) && ntokens('pShelf') >= 2;
    otherwise
        fire = 1;
end
