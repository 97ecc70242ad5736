% normrnd for Octave without the statistics package (bench/gpensim_random.py): MATLAB's meaning, from randn;
% normrnd(mu, sigma) one number, normrnd(mu, sigma, [m, n]) or normrnd(mu, sigma, m, n) an m-by-n array
function r = normrnd(mu, sigma, varargin)
  if isempty(varargin)
    r = mu + sigma * randn();
  else
    r = mu + sigma * randn(varargin{:});
  end
end
