function [] = MOD_Capper_POST(transition)
global global_info
if ismember(transition.name, {'tCap', 'tCapSparkling'})
    global_info.produced = global_info.produced + 1;
    if global_info.produced >= global_info.ORDER
        global_info.line = 'done';
    end
end
