// The `speechface/features` entry: the audio features the models are trained on (a port of
// training/speechface_training/features/, matched to its golden vectors) and the resampler, for a user who computes
// features or resamples outside SpeechFace. Listed one line each in docs/exports.md.
export {
  FEATURE_CONFIG_FORMAT_VERSION,
  featureDimension,
  featureNames,
  parseFeatureConfig,
  type EnergyConfig,
  type FeatureConfig,
  type FeatureNormalizationConfig,
  type LpcConfig,
  type MelConfig,
  type PitchConfig,
  type RastaPlpConfig,
} from './features/featureConfig.ts';
export { computeFeatures, type FeatureFrames } from './features/computeFeatures.ts';
export { StreamingFeatureExtractor } from './features/StreamingFeatureExtractor.ts';
export { CausalNormalizer, causalNormalize, globalNormalize } from './features/normalization.ts';
export { MAX_ABS_SAMPLE, checkSamples } from './features/checkSamples.ts';
export { resample } from './audio/resample/resample.ts';
export { StreamingResampler } from './audio/resample/StreamingResampler.ts';
export {
  ANTI_ALIASED_RESAMPLER_SPEC,
  DEFAULT_RESAMPLER_SPEC,
  MAX_RESAMPLER_RATE_HZ,
  MIN_RESAMPLER_RATE_HZ,
  SCIPY_RESAMPLE_POLY_SPEC,
  type KaiserResamplerSpec,
  type ResamplerSpec,
  type ScipyResamplePolySpec,
} from './audio/resample/resamplerDesign.ts';
