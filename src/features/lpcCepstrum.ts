/**
 * Cepstrum c_1 … c_count of the all-pole model 1 / A(z), A(z) = 1 + Σ_{k=1..p} a_k z^−k, gain excluded
 * (lpc.py `lpc_to_cepstrum`; Markel & Gray):  c_n = −a_n − Σ_{k=1..n−1} (k/n)·c_k·a_{n−k},  a_m = 0 for m > p.
 * `coefficients` [p + 1] with a_0 = 1; `out` [count].
 */
export function lpcToCepstrum(
  coefficients: Float64Array,
  count: number,
  out: Float64Array = new Float64Array(count),
): Float64Array {
  const order = coefficients.length - 1;
  for (let n = 1; n <= count; n++) {
    let value = n <= order ? -(coefficients[n] ?? 0) : 0;
    for (let k = Math.max(1, n - order); k < n; k++) value -= (k / n) * (out[k - 1] ?? 0) * (coefficients[n - k] ?? 0);
    out[n - 1] = value;
  }
  return out;
}
