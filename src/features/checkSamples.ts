import { FEATURE_ERROR_CODES, FeatureError } from './featureError.ts';

/** Float audio may overshoot full scale by a hair after decoding; more is a wrong scale (extractor.py). */
export const MAX_ABS_SAMPLE = 1.001;

/**
 * Throw a `FeatureError` naming the first sample that is NaN/±∞ or, with `checkRange`, outside
 * [−1.001, 1.001] (extractor.py `check_samples`). `firstIndex` numbers the samples in the message (a stream's
 * running count). The feature functions check finiteness only, as extractor.py `extract_features_at_rate`
 * does: a resampler's output may overshoot full scale slightly on valid audio; check the range where audio
 * enters, before resampling.
 */
export function checkSamples(samples: Float32Array, firstIndex = 0, checkRange = false): void {
  if (!(samples instanceof Float32Array)) {
    throw new FeatureError(
      FEATURE_ERROR_CODES.badSamplesDtype,
      'samples must be a Float32Array of mono audio in [-1, 1]: convert 16-bit PCM with value / 32768',
    );
  }
  for (let i = 0; i < samples.length; i++) {
    const value = samples[i] ?? 0;
    if (!Number.isFinite(value)) {
      throw new FeatureError(
        FEATURE_ERROR_CODES.nonFiniteSamples,
        `sample ${firstIndex + i} is ${value}: remove NaN/inf from the audio`,
      );
    }
    if (checkRange && Math.abs(value) > MAX_ABS_SAMPLE) {
      throw new FeatureError(
        FEATURE_ERROR_CODES.samplesOutOfRange,
        `sample ${firstIndex + i} is ${value}, outside [-1, 1]: scale the audio (16-bit PCM: divide by 32768)`,
      );
    }
  }
}
