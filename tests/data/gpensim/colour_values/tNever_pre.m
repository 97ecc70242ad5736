function [fire, transition] = tNever_pre(transition)
tokID = tokenArrivedEarly('pQ', 1);
colors = get_color('pQ', tokID);
transition.selected_tokens = tokID;
fire = strcmp(colors{1}, 'gamma');
