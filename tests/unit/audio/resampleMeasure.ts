// Measurements of a resampler's frequency response by sine fitting, shared by the tests and
// scripts/bench-features.ts.
import { resample, type ResamplerSpec } from '../../../src/audio/index.ts';

/** A sine of `frequencyHz` at `rateHz`, `lengthSeconds` long, amplitude `amplitude`; [samples]. */
export function sine(frequencyHz: number, rateHz: number, lengthSeconds: number, amplitude = 0.5): Float32Array {
  const length = Math.round(lengthSeconds * rateHz);
  const samples = new Float32Array(length);
  for (let i = 0; i < length; i++) samples[i] = amplitude * Math.sin((2 * Math.PI * frequencyHz * i) / rateHz);
  return samples;
}

export interface SineResponse {
  /** Amplitude of the fitted sine at the input frequency, output / input, dB (meaningful below Nyquist). */
  gainDb: number;
  /** RMS of what is left after removing the fitted sine (aliases, images, noise), relative to the input RMS, dB. */
  residualDb: number;
}

/**
 * Resample a sine and fit a sine of the same frequency to the output by least squares, away from the edges
 * (`marginSeconds` each side, where the zero padding before and after the signal shows).
 */
export function sineResponse(
  frequencyHz: number,
  fromHz: number,
  toHz: number,
  spec: ResamplerSpec,
  marginSeconds = 0.05,
): SineResponse {
  const amplitude = 0.5;
  const output = resample(sine(frequencyHz, fromHz, 0.4, amplitude), fromHz, toHz, spec);
  const first = Math.ceil(marginSeconds * toHz);
  const last = output.length - first;
  const inOutputBand = frequencyHz < toHz / 2;
  // Normal equations of y ≈ a sin(ωn) + b cos(ωn).
  let ss = 0;
  let cc = 0;
  let sc = 0;
  let ys = 0;
  let yc = 0;
  for (let n = first; n < last; n++) {
    const phase = (2 * Math.PI * frequencyHz * n) / toHz;
    const s = Math.sin(phase);
    const c = Math.cos(phase);
    const y = output[n] ?? 0;
    ss += s * s;
    cc += c * c;
    sc += s * c;
    ys += y * s;
    yc += y * c;
  }
  const determinant = ss * cc - sc * sc;
  const a = inOutputBand ? (ys * cc - yc * sc) / determinant : 0;
  const b = inOutputBand ? (yc * ss - ys * sc) / determinant : 0;
  let residualPower = 0;
  for (let n = first; n < last; n++) {
    const phase = (2 * Math.PI * frequencyHz * n) / toHz;
    const residual = (output[n] ?? 0) - a * Math.sin(phase) - b * Math.cos(phase);
    residualPower += residual * residual;
  }
  const inputRms = amplitude / Math.SQRT2;
  return {
    gainDb: 20 * Math.log10(Math.hypot(a, b) / amplitude),
    residualDb: 20 * Math.log10(Math.sqrt(residualPower / (last - first)) / inputRms),
  };
}

/** Frequencies, Hz: `count` evenly spaced from `fromHz` to `toHz` inclusive. */
export function frequencyGrid(fromHz: number, toHz: number, count: number): number[] {
  return Array.from({ length: count }, (_, i) => fromHz + ((toHz - fromHz) * i) / (count - 1));
}

/** Worst passband deviation (dB, absolute) and worst alias/image residual (dB) up to `passbandEdge` × lower Nyquist. */
export function passbandReport(
  fromHz: number,
  toHz: number,
  passbandEdge: number,
  spec: ResamplerSpec,
): { rippleDb: number; residualDb: number } {
  const lowerNyquistHz = Math.min(fromHz, toHz) / 2;
  let rippleDb = 0;
  let residualDb = -Infinity;
  for (const frequencyHz of frequencyGrid(20, passbandEdge * lowerNyquistHz, 16)) {
    const response = sineResponse(frequencyHz, fromHz, toHz, spec);
    rippleDb = Math.max(rippleDb, Math.abs(response.gainDb));
    residualDb = Math.max(residualDb, response.residualDb);
  }
  return { rippleDb, residualDb };
}

/**
 * Worst output level (dB re input) of a sine between `stopbandStart` × the output Nyquist frequency and the
 * input Nyquist frequency (downsampling): what aliases into the output.
 */
export function stopbandReport(fromHz: number, toHz: number, stopbandStart: number, spec: ResamplerSpec): number {
  let worstDb = -Infinity;
  for (const frequencyHz of frequencyGrid(stopbandStart * (toHz / 2), 0.99 * (fromHz / 2), 16)) {
    worstDb = Math.max(worstDb, sineResponse(frequencyHz, fromHz, toHz, spec).residualDb);
  }
  return worstDb;
}
