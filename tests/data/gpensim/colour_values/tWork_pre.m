function [fire, transition] = tWork_pre(transition)
tokID = tokenArrivedEarly('pQ', 1);
colors = get_color('pQ', tokID);
kind = colors{1};
n = str2num(colors{2});
if n >= 2
    fire = 0;
    return
end
transition.new_color = {kind, num2str(n + 1)};
transition.override = 1;
transition.selected_tokens = tokID;
fire = 1;
