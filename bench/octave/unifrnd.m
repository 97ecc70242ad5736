% unifrnd for Octave without the statistics package (bench/gpensim_random.py): MATLAB's meaning, from rand/randn
function r = unifrnd(a, b)
  r = a + (b - a) * rand();
end
