import { StreamingResampler } from './StreamingResampler.ts';
import type { ResamplerSpec } from './resamplerDesign.ts';

/**
 * Resample a whole signal from `fromHz` to `toHz` (integer rates, 8–96 kHz): the same filter and code as
 * `StreamingResampler`, so offline analysis and the worklet give the same samples. Returns
 * ceil(samples.length · toHz / fromHz) samples, time-aligned with the input (sample n at n / toHz seconds).
 */
export function resample(samples: Float32Array, fromHz: number, toHz: number, spec?: ResamplerSpec): Float32Array {
  const resampler = new StreamingResampler(fromHz, toHz, spec);
  const output = new Float32Array(resampler.totalOutputLength(samples.length));
  const scratch = new Float32Array(resampler.maxOutputLength(samples.length) + resampler.maxFlushLength());
  const processed = resampler.process(samples, scratch);
  const flushed = resampler.flush(scratch.subarray(processed));
  output.set(scratch.subarray(0, Math.min(processed + flushed, output.length)));
  return output;
}
