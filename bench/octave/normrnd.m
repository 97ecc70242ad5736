% normrnd for Octave without the statistics package (bench/gpensim_random.py): MATLAB's meaning, from rand/randn
function r = normrnd(mu, sigma)
  r = mu + sigma * randn();
end
