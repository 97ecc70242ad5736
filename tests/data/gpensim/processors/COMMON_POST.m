function [] = COMMON_POST(transition)
global global_info
if strcmp(transition.name, 'tBake')
    global_info.made = global_info.made + 1;
    global_info.oven = 'cold';
elseif strcmp(transition.name, 'tSell')
    disp(['sold two at ', num2str(current_time())]);
end
