// The feature code a sidecar asks for: src/features/'s streaming extractor for its FeatureConfig, and the
// normaliser its `normalization` names.
import { SpeechFaceError } from '../errors.ts';
import { createGlobalNormalizer, type FeatureNormalizer, type StreamingFeatures } from './featureSource.ts';
import type { ModelSidecar } from './sidecar.ts';

export function createModelFeatures(sidecar: ModelSidecar): {
  features: StreamingFeatures;
  normalizer: FeatureNormalizer;
} {
  if (sidecar.normalization.kind !== 'global')
    throw new SpeechFaceError(
      'MODEL_INCOMPATIBLE',
      `normalization.kind "${sidecar.normalization.kind}" is not wired in yet`,
    );
  const normalizer = createGlobalNormalizer(sidecar.normalization.mean, sidecar.normalization.std);
  throw new SpeechFaceError(
    'MODEL_INCOMPATIBLE',
    `the feature configuration of preset "${sidecar.preset}" has no streaming extractor in this build (${normalizer ? 'src/features' : ''})`,
  );
}
