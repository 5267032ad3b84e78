// A small, real streaming feature extractor for testing the FAP stream on its own (the model's own features live in
// src/features/): per frame of `window` samples every `hop`, [log energy, zero-crossing rate, mean, peak].
import type { FeatureNormalizer, StreamingFeatures } from '../../../../src/inference/featureSource.ts';

export function frameStatistics(window: number, hop: number): StreamingFeatures {
  let buffer = new Float32Array(0);
  let start = 0; // index in `buffer` of the next frame's first sample
  return {
    dimension: 4,
    push(samples) {
      const joined = new Float32Array(buffer.length - start + samples.length);
      joined.set(buffer.subarray(start));
      joined.set(samples, buffer.length - start);
      buffer = joined;
      start = 0;
      const frames: number[] = [];
      while (start + window <= buffer.length) {
        const frame = buffer.subarray(start, start + window);
        let energy = 0;
        let crossings = 0;
        let sum = 0;
        let peak = 0;
        for (let i = 0; i < window; i += 1) {
          energy += frame[i]! * frame[i]!;
          sum += frame[i]!;
          peak = Math.max(peak, Math.abs(frame[i]!));
          if (i > 0 && frame[i]! >= 0 !== frame[i - 1]! >= 0) crossings += 1;
        }
        frames.push(Math.log10(energy / window + 1e-10), crossings / window, sum / window, peak);
        start += hop;
      }
      return Float32Array.from(frames);
    },
    flush: () => new Float32Array(0),
    reset() {
      buffer = new Float32Array(0);
      start = 0;
    },
  };
}

export const identityNormalizer: FeatureNormalizer = { normalize: (frames) => frames.slice(), reset() {} };
