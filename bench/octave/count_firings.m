function count_firings(msf, n)
% Run the GPenSIM main file `msf` (in the current folder) n times and print, per run, how often each
% transition fired (GPenSIM's LOG: one row per completed firing).  For bench/gpensim_random.py; it only
% reads GPenSIM's results.  Each run draws from Octave's own stream, seeded differently at every start.
  for k = 1:n
    evalin('base', ['clear all; global global_info; ' msf ';']);
    sim = evalin('base', 'sim');
    L = sim.LOG;
    Ps = sim.No_of_places;
    c = zeros(1, sim.No_of_transitions);
    for r = 1:size(L, 1)
      t = L(r, Ps + 1);
      if t
        c(t) = c(t) + 1;
      end
    end
    for t = 1:sim.No_of_transitions
      printf('%s=%d ', sim.global_transitions(t).name, c(t));
    end
    printf('\n');
  end
end
