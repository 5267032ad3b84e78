/**
 * Log mel band energies, a port of `training/speechface_training/features/mel.py`: HTK mel scale, triangular
 * filters with peak 1 (no area normalisation; librosa.filters.mel(htk=True, norm=None)), float64.
 */
import type { MelConfig } from './featureConfig.ts';
import { bandPower, filterbankSupport } from './filterbankSupport.ts';

/** HTK mel: m = 2595·log10(1 + f/700), Hz → mel. */
export function hzToMel(frequencyHz: number): number {
  return 2595 * Math.log10(1 + frequencyHz / 700);
}

/** f = 700·(10^(m/2595) − 1), mel → Hz. */
export function melToHz(mel: number): number {
  return 700 * (10 ** (mel / 2595) - 1);
}

/**
 * Triangle weights [bands, fftSize/2 + 1] row-major: edges e_0..e_{B+1} equally spaced in mel from lowHz to
 * highHz; W[b, k] = max(0, min((f_k − e_b)/(e_{b+1} − e_b), (e_{b+2} − f_k)/(e_{b+2} − e_{b+1}))).
 */
export function melFilterbank(config: MelConfig, fftSize: number, sampleRateHz: number): Float64Array {
  const bins = fftSize / 2 + 1;
  const edgeCount = config.bandCount + 2;
  const start = hzToMel(config.lowHz);
  const stop = hzToMel(config.highHz);
  const step = (stop - start) / (edgeCount - 1);
  // numpy.linspace: i·step + start, the last one exactly `stop`.
  const edgesHz = Float64Array.from({ length: edgeCount }, (_, i) =>
    melToHz(i === edgeCount - 1 ? stop : i * step + start),
  );
  const weights = new Float64Array(config.bandCount * bins);
  for (let b = 0; b < config.bandCount; b++) {
    const lower = edgesHz[b] ?? 0;
    const centre = edgesHz[b + 1] ?? 0;
    const upper = edgesHz[b + 2] ?? 0;
    for (let k = 0; k < bins; k++) {
      const frequencyHz = (k * sampleRateHz) / fftSize;
      const rising = (frequencyHz - lower) / (centre - lower);
      const falling = (upper - frequencyHz) / (upper - centre);
      weights[b * bins + k] = Math.max(0, Math.min(rising, falling));
    }
  }
  return weights;
}

/**
 * Log mel band power in dB of one frame: M[b] = 10·log10(max(Σ_k W[b, k]·P[k], powerFloor)). `power`
 * [bins] is the power spectrum of the pre-emphasised Hamming-windowed frame; `filterbank` [bands, bins];
 * `out` [bands], written from `outOffset`; `support` [bands, 2] is `filterbankSupport(filterbank, bands)` (pass it
 * precomputed to skip the zero weights without computing it per call).
 */
export function logMelDb(
  power: Float64Array,
  filterbank: Float64Array,
  config: MelConfig,
  out: Float64Array | Float32Array,
  outOffset = 0,
  support: Uint32Array = filterbankSupport(filterbank, config.bandCount),
): void {
  for (let b = 0; b < config.bandCount; b++) {
    const sum = bandPower(power, filterbank, support, b);
    out[outOffset + b] = 10 * Math.log10(Math.max(sum, config.powerFloor));
  }
}
