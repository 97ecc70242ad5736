function [fire, transition] = tMove_pre(transition)
tokenId = tokenArrivedEarly('pQ', 1);
colors = get_color('pQ', tokenId);
transition.new_color = colors;
transition.override = 1;
transition.selected_tokens = tokenId;
fire = tokenId;
