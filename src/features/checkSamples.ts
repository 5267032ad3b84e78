import { SpeechFaceError } from '../errors.ts';

/** Float audio may overshoot full scale by a hair after decoding; more is a wrong scale (extractor.py). */
export const MAX_ABS_SAMPLE = 1.001;
/** Sample rates the runtime takes as input, Hz (integers); the resampler converts them to the model's. */
export const MIN_INPUT_RATE_HZ = 8000;
export const MAX_INPUT_RATE_HZ = 96000;

export interface SampleCheck {
  /** The signal's rate, Hz: checked to be an integer from MIN_INPUT_RATE_HZ to MAX_INPUT_RATE_HZ when given. */
  sampleRateHz?: number;
  /** Also refuse samples outside [−1.001, 1.001] (where audio enters; default false: finiteness only). */
  checkRange?: boolean;
  /** Index of `samples[0]` in the whole signal, for the message (a stream's running count). Default 0. */
  firstIndex?: number;
  /** What the samples are, for the message ("the pushed chunk"); default none. */
  label?: string;
}

/**
 * The one check of audio samples (extractor.py `check_samples`): a Float32Array (INVALID_SAMPLE_TYPE), at a rate
 * the runtime takes (UNSUPPORTED_SAMPLE_RATE), every sample finite (NON_FINITE_SAMPLES) and, with `checkRange`, in
 * [−1.001, 1.001] (SAMPLES_OUT_OF_RANGE); the error names the first bad one. The feature functions check
 * finiteness only, as extractor.py `extract_features_at_rate` does: a resampler's output may overshoot full scale
 * slightly on valid audio, so the range is checked where audio enters, before resampling.
 */
export function checkSamples(samples: Float32Array, check: SampleCheck = {}): void {
  const { sampleRateHz, checkRange = false, firstIndex = 0, label } = check;
  const where = label ? `${label}: ` : '';
  if (!(samples instanceof Float32Array))
    throw new SpeechFaceError(
      'INVALID_SAMPLE_TYPE',
      `${where}samples must be a Float32Array, got ${describe(samples)}`,
    );
  if (
    sampleRateHz !== undefined &&
    !(Number.isInteger(sampleRateHz) && sampleRateHz >= MIN_INPUT_RATE_HZ && sampleRateHz <= MAX_INPUT_RATE_HZ)
  )
    throw new SpeechFaceError(
      'UNSUPPORTED_SAMPLE_RATE',
      `${label ?? 'the audio'} has sample rate ${sampleRateHz} Hz, outside the integer rates ${MIN_INPUT_RATE_HZ} to ` +
        `${MAX_INPUT_RATE_HZ} Hz`,
    );
  for (let i = 0; i < samples.length; i++) {
    const value = samples[i]!;
    if (!Number.isFinite(value))
      throw new SpeechFaceError('NON_FINITE_SAMPLES', `${where}sample ${firstIndex + i} is ${value}`);
    if (checkRange && Math.abs(value) > MAX_ABS_SAMPLE)
      throw new SpeechFaceError(
        'SAMPLES_OUT_OF_RANGE',
        `${where}sample ${firstIndex + i} is ${value}, outside [-1, 1]`,
      );
  }
}

function describe(value: unknown): string {
  if (value === null || typeof value !== 'object') return String(value);
  return (value as object).constructor?.name ?? 'an object';
}
