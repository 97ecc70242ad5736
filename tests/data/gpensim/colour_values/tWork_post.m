function [] = tWork_post(transition)
global global_info
global_info.worked = global_info.worked + 1;
