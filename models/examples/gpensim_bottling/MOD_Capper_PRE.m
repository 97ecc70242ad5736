function [fire, transition] = MOD_Capper_PRE(transition)
% still water gets a plain cap, sparkling water a pressure cap: each capper
% takes the oldest bottle of its colour from the conveyor's end
fire = 1;
if strcmp(transition.name, 'tCap')
    tokID = tokenAnyColor('pCapQ', 1, {'still'});
    transition.selected_tokens = tokID;
    fire = tokID;
elseif strcmp(transition.name, 'tCapSparkling')
    tokID = tokenAnyColor('pCapQ', 1, {'sparkling'});
    transition.selected_tokens = tokID;
    transition.new_color = 'pressure_cap';   % added to the bottle's colours
    fire = tokID;
end
