import type { RealFft } from './fft.ts';

/**
 * Power spectrum of a windowed frame normalised by the window energy (spectrum.py `power_spectrum`):
 *   P[k] = |rfft(x_w, fftSize)[k]|² / Σ_n w[n]²,  k = 0..fftSize/2, bin k at k·fs/fftSize Hz.
 * White noise of variance σ² gives E[P[k]] = σ². `windowEnergy` = Σ w²; `out` [fftSize/2 + 1].
 */
export function powerSpectrum(
  windowedFrame: Float64Array,
  fft: RealFft,
  windowEnergy: number,
  out: Float64Array = new Float64Array(fft.size / 2 + 1),
): Float64Array {
  fft.powerSpectrum(windowedFrame, out);
  for (let k = 0; k < out.length; k++) out[k] = (out[k] ?? 0) / windowEnergy;
  return out;
}

/** Sum of squares of `window` [N]: the normaliser of `powerSpectrum`. */
export function windowEnergy(window: Float64Array): number {
  let sum = 0;
  for (const value of window) sum += value * value;
  return sum;
}
