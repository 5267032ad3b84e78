/**
 * Linear prediction by the autocorrelation method: the prediction-error filter A(z) = 1 + Σ_{k=1..p} a_k z^−k
 * (librosa.lpc's sign convention: `a[0] = 1`), from the autocorrelation r[0..p] by Levinson–Durbin recursion.
 */
export interface LinearPrediction {
  /** [order + 1]: 1, a_1 … a_p. */
  coefficients: Float64Array;
  /** Prediction error power (the residual energy per sample, in the autocorrelation's units). */
  errorPower: number;
}

/** Biased autocorrelation r[k] = Σ_n x[n] x[n + k] of `frame` [length], lags 0..maxLag; out [maxLag + 1]. */
export function autocorrelation(
  frame: Float64Array,
  maxLag: number,
  out: Float64Array = new Float64Array(maxLag + 1),
): Float64Array {
  const length = frame.length;
  for (let lag = 0; lag <= maxLag; lag++) {
    let sum = 0;
    for (let n = 0; n + lag < length; n++) sum += (frame[n] ?? 0) * (frame[n + lag] ?? 0);
    out[lag] = sum;
  }
  return out;
}

/**
 * Solve the normal equations Σ_j a_j·r[|i−j|] = −r[i] (i = 1..p) for A(z) of `order` from `r` [≥ order + 1]
 * (lpc.py `levinson_durbin`): `floor` is added to r[0] first, so an all-zero frame gives A(z) = 1; a step whose
 * error is not positive uses reflection 0 (keeps a degenerate frame finite). `out` [order + 1] and `scratch`
 * [order + 1] avoid an allocation per frame.
 */
export function levinsonDurbin(
  r: Float64Array,
  order: number,
  floor = 0,
  out: Float64Array = new Float64Array(order + 1),
  scratch: Float64Array = new Float64Array(order + 1),
): LinearPrediction {
  out.fill(0);
  out[0] = 1;
  let error = (r[0] ?? 0) + floor;
  for (let i = 1; i <= order; i++) {
    let acc = r[i] ?? 0;
    for (let j = 1; j < i; j++) acc += (out[j] ?? 0) * (r[i - j] ?? 0);
    const reflection = error > 0 ? -acc / error : 0;
    scratch.set(out);
    for (let j = 1; j < i; j++) out[j] = (scratch[j] ?? 0) + reflection * (scratch[i - j] ?? 0);
    out[i] = reflection;
    error *= 1 - reflection * reflection;
  }
  return { coefficients: out, errorPower: error };
}
