function [] = tGen_post(transition)
global global_info
global_info.made = global_info.made + 1;
