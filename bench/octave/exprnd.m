% exprnd for Octave without the statistics package (bench/gpensim_random.py): MATLAB's meaning, from rand/randn
function r = exprnd(mu)
  r = -mu * log(rand());
end
