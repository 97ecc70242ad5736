function [fire, transition] = tDone_pre(transition)
tokID = tokenArrivedEarly('pQ', 1);
colors = get_color('pQ', tokID);
transition.selected_tokens = tokID;
fire = strcmp(colors{1}, 'alpha') && str2double(colors{2}) >= 2;
