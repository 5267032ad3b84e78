/**
 * Kaiser window helpers (Kaiser & Schafer 1980; the design formulas of Oppenheim & Schafer, "Discrete-Time
 * Signal Processing", section 7.6).
 */

/** Modified Bessel function of the first kind, order 0, by its power series (converges for all x). */
export function besselI0(x: number): number {
  const quarterSquare = (x * x) / 4;
  let term = 1;
  let sum = 1;
  for (let k = 1; k < 500; k++) {
    term *= quarterSquare / (k * k);
    sum += term;
    if (term < sum * 1e-17) break;
  }
  return sum;
}

/** Kaiser's beta for a stopband attenuation in dB (positive, e.g. 80). */
export function kaiserBeta(attenuationDb: number): number {
  if (attenuationDb > 50) return 0.1102 * (attenuationDb - 8.7);
  if (attenuationDb >= 21) return 0.5842 * (attenuationDb - 21) ** 0.4 + 0.07886 * (attenuationDb - 21);
  return 0;
}

/**
 * Kaiser's estimate of the filter order (length − 1) that reaches `attenuationDb` with a transition band of
 * `transitionWidth` cycles per sample (0 < width < 0.5).
 */
export function kaiserOrder(attenuationDb: number, transitionWidth: number): number {
  return Math.ceil((attenuationDb - 7.95) / (2.285 * 2 * Math.PI * transitionWidth));
}

/** The Kaiser window at a position `u` in [-1, 1] (0 is the centre); 0 outside. */
export function kaiserWindowAt(u: number, beta: number): number {
  if (u <= -1 || u >= 1) return 0;
  return besselI0(beta * Math.sqrt(1 - u * u)) / besselI0(beta);
}
