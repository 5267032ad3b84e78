import { SpeechFaceError } from '../errors.ts';

/** Float audio may overshoot full scale by a hair after decoding; more is a wrong scale (extractor.py). */
export const MAX_ABS_SAMPLE = 1.001;

/**
 * Throw a `SpeechFaceError` naming the first sample that is NaN/±∞ or, with `checkRange`, outside
 * [−1.001, 1.001] (extractor.py `check_samples`). `firstIndex` numbers the samples in the message (a stream's
 * running count). The feature functions check finiteness only, as extractor.py `extract_features_at_rate`
 * does: a resampler's output may overshoot full scale slightly on valid audio; check the range where audio
 * enters, before resampling.
 */
export function checkSamples(samples: Float32Array, firstIndex = 0, checkRange = false): void {
  if (!(samples instanceof Float32Array)) {
    throw new SpeechFaceError('INVALID_SAMPLE_TYPE', `samples must be a Float32Array, got ${describe(samples)}`);
  }
  for (let i = 0; i < samples.length; i++) {
    const value = samples[i] ?? 0;
    if (!Number.isFinite(value)) {
      throw new SpeechFaceError('NON_FINITE_SAMPLES', `sample ${firstIndex + i} is ${value}`);
    }
    if (checkRange && Math.abs(value) > MAX_ABS_SAMPLE) {
      throw new SpeechFaceError('SAMPLES_OUT_OF_RANGE', `sample ${firstIndex + i} is ${value}, outside [-1, 1]`);
    }
  }
}

function describe(value: unknown): string {
  if (value === null || typeof value !== 'object') return String(value);
  return (value as object).constructor?.name ?? 'an object';
}
