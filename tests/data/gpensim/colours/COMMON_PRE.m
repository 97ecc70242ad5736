function [fire, transition] = COMMON_PRE(transition)
% Colours: new_color (one colour or a set), override, and the selectors
% tokenAnyColor / tokenEXColor / tokenAllColor / tokenWOAnyColor with
% transition.selected_tokens.  (pnc test model, GPenSIM v10)
switch transition.name
    case 'tPaint'
        if ntokens('pIn') > 3
            transition.new_color = 'red';
        else
            transition.new_color = {'blue', 'rush'};
        end
        fire = 1;
    case 'tSortRed'
        tokID = tokenAnyColor('pA', 1, {'red'});
        transition.selected_tokens = tokID;
        fire = tokID;
    case 'tSortBlue'
        tokID = tokenEXColor('pA', 1, {'blue', 'rush'});
        transition.selected_tokens = tokID;
        fire = tokID;
    case 'tRecolour'
        transition.new_color = 'green';
        transition.override = 1;
        fire = 1;
    case 'tCheck'
        tokID = tokenAllColor('pMix', 1, {'red', 'green'});
        transition.selected_tokens = tokID;
        fire = tokID;
    case 'tOdd'
        tokID = tokenWOAnyColor('pMix', 1, {'green'});
        transition.selected_tokens = tokID;
        fire = tokID;
    otherwise
        fire = 1;
end
