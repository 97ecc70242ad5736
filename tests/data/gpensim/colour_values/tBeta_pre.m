function [fire, transition] = tBeta_pre(transition)
tokID = tokenAnyColor('pQ', 1, {'beta'});
if tokID
    colors = get_color('pQ', tokID);
    fire = strcmp(colors{2}, '2');
else
    fire = 0;
end
transition.selected_tokens = tokID;
