/**
 * Hamming window w[n] = 0.54 − 0.46 cos(2πn / (N − 1)), n = 0..N−1 (symmetric, numpy.hamming; framing.py `hamming_window`); with
 * `periodic` the denominator is N (scipy.signal.get_window's default).
 */
export function hammingWindow(length: number, periodic = false): Float64Array {
  const window = new Float64Array(length);
  if (length === 1) {
    window[0] = 1;
    return window;
  }
  const denominator = periodic ? length : length - 1;
  for (let n = 0; n < length; n++) window[n] = 0.54 - 0.46 * Math.cos((2 * Math.PI * n) / denominator);
  return window;
}
