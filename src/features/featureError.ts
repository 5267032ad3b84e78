/**
 * Codes shared with the Python reference (`training/speechface_training/features/errors.py` and the modules that
 * raise), so a message from either side names the same problem.
 */
export const FEATURE_ERROR_CODES = {
  badFeatureConfig: 'bad_feature_config',
  badSamplesDtype: 'bad_samples_dtype',
  nonFiniteSamples: 'non_finite_samples',
  samplesOutOfRange: 'samples_out_of_range',
  badNormalization: 'bad_normalization',
  internalNonFinite: 'internal_non_finite',
} as const;

export type FeatureErrorCode = (typeof FEATURE_ERROR_CODES)[keyof typeof FEATURE_ERROR_CODES];

/** Bad input or configuration for the audio features; the message names the problem and the fix. */
export class FeatureError extends Error {
  readonly code: FeatureErrorCode;

  constructor(code: FeatureErrorCode, message: string) {
    super(`${code}: ${message}`);
    this.name = 'FeatureError';
    this.code = code;
  }
}
