/**
 * First-order pre-emphasis y[n] = x[n] − α·x[n−1] (framing.py `pre_emphasize`), float64 out. `previous` is
 * x[−1] (0 at the signal start; a stream passes its last sample). Writes samples.length values into `out`.
 */
export function preEmphasize(
  samples: Float32Array,
  coefficient: number,
  previous = 0,
  out: Float64Array = new Float64Array(samples.length),
): Float64Array {
  let last = previous;
  for (let n = 0; n < samples.length; n++) {
    const value = samples[n] ?? 0;
    out[n] = value - coefficient * last;
    last = value;
  }
  return out;
}
