function record_trace(model_dir, msf)
% Run a GPenSIM main simulation file and print what GPenSIM made of it: the
% net (as pnstruct and initialdynamics built it) and every firing.  Written
% for pnc's tests (tests/gpensim_oracle.py runs it under GNU Octave); it only
% reads GPenSIM's results.  The main file must leave gpensim()'s result in `sim`.
%   octave-cli --eval "addpath(genpath(GPENSIM)); addpath(HERE); record_trace(DIR, 'msf')"
  cd(model_dir);
  try
    evalin('base', msf);
  catch problem
    % what follows gpensim() (plots, printing) may fail headless; the results are in `sim` already
    if ~evalin('base', 'exist(''sim'', ''var'')')
      rethrow(problem);
    end
  end
  sim = evalin('base', 'sim');
  global global_info
  Ps = sim.No_of_places;
  Ts = sim.No_of_transitions;
  A = sim.incidence_matrix;
  inhibitors = 0;
  if sim.Inhibitors_exist
    inhibitors = nnz(isfinite(sim.inhibitor_matrix));
  end
  printf('net places=%d transitions=%d arcs=%d inhibitors=%d\n', Ps, Ts, nnz(A), inhibitors);
  for p = 1:Ps
    printf('place %s m0=%d\n', sim.global_places(p).name, sim.LOG(1, p));
  end
  for t = 1:Ts
    printf('transition %s ft=%.10g ip=%.10g\n', sim.global_transitions(t).name, ...
           sim.Set_of_Firing_Times(t), sim.priority_list(t));
  end
  printf('delta_T %.10g\n', sim.delta_T);
  L = sim.LOG;
  for r = 1:size(L, 1)
    t = L(r, Ps + 1);
    if t
      printf('fire %.10g %.10g %s\n', L(r, Ps + 5), L(r, Ps + 6), sim.global_transitions(t).name);
    end
  end
  printf('end %.10g\n', sim.current_time);
  printf('marking');
  for p = 1:Ps
    if sim.X(p)
      printf(' %s=%d', sim.global_places(p).name, sim.X(p));
    end
  end
  printf('\n');
  names = sort(fieldnames(global_info));
  for i = 1:numel(names)
    v = global_info.(names{i});
    if (isnumeric(v) || islogical(v)) && isscalar(v)
      printf('global %s=%.10g\n', names{i}, double(v));
    end
  end
end
