function [png] = line_pdf()
global global_info
png.PN_name = 'Line';
png.set_of_Ps = {'pRaw'};
png.set_of_Ts = {};
png.set_of_As = {};
for i = 1:global_info.LINES
    station = ['tStation', int2str(i)];
    out = ['pPart', num2str(i)];
    png.set_of_Ts{end+1} = station;
    png.set_of_Ps = [png.set_of_Ps, {out}];
    png.set_of_As = [png.set_of_As, {'pRaw', station, 1, station, out, 1}];
end
if global_info.WITH_QC
    png.set_of_Ps{end+1} = 'pChecked';
    png.set_of_Ts{end+1} = 'tQC';
    png.set_of_As = [png.set_of_As, {'pPart1', 'tQC', 1, 'tQC', 'pChecked', 1}];
else
    png.set_of_Ps{end+1} = 'pUnchecked';
end
switch global_info.MODE
    case {'fast', 'turbo'}
        weight = 1;
    otherwise
        weight = 2;
end
png.set_of_Is = {'pChecked', 'tStation1', weight + 1};
