/**
 * Framing as the contract states it: frame i covers samples [i·hop, i·hop + window), no padding, so a signal
 * of N samples has max(0, floor((N − window) / hop) + 1) frames.
 */

/** Number of complete frames in `sampleCount` samples; `windowSamples`, `hopSamples` in samples. */
export function frameCount(sampleCount: number, windowSamples: number, hopSamples: number): number {
  if (sampleCount < windowSamples) return 0;
  return Math.floor((sampleCount - windowSamples) / hopSamples) + 1;
}

/**
 * Copy frame `index` of `samples` into `out` [windowSamples] multiplied by `window` [windowSamples]
 * (float64: the DSP downstream runs in double precision, as numpy does).
 */
export function windowedFrame(
  samples: Float32Array,
  start: number,
  window: Float64Array,
  out: Float64Array = new Float64Array(window.length),
): Float64Array {
  for (let i = 0; i < window.length; i++) out[i] = (samples[start + i] ?? 0) * (window[i] ?? 0);
  return out;
}
