// The feature code a sidecar asks for: src/features/'s streaming extractor for its FeatureConfig, and the
// normaliser its `normalization` names (causal: running statistics from the sidecar's prior; global: fixed).
import { CausalNormalizer, globalNormalize, StreamingFeatureExtractor } from '../features/index.ts';
import { modelFeatureConfig } from './modelFeatureConfig.ts';
import type { FeatureNormalizer, StreamingFeatures } from './featureSource.ts';
import type { ModelSidecar } from './sidecar.ts';

export { modelFeatureConfig };

export function createModelFeatures(sidecar: ModelSidecar): {
  features: StreamingFeatures;
  normalizer: FeatureNormalizer;
} {
  const config = modelFeatureConfig(sidecar);
  const extractor = new StreamingFeatureExtractor(config);
  const { dimension } = extractor;
  const features: StreamingFeatures = {
    dimension,
    push: (samples) => extractor.push(samples).data,
    flush: () => extractor.flush().data,
    reset: () => extractor.reset(),
  };
  const { mean, std, kind } = sidecar.normalization;
  const frames = (data: Float32Array) => ({ frames: data.length / dimension, dimension, data });
  let normalizer: FeatureNormalizer;
  if (kind === 'causal') {
    const causal = new CausalNormalizer(config, mean, std);
    normalizer = { normalize: (data) => causal.normalize(frames(data)).data, reset: () => causal.reset() };
  } else {
    normalizer = { normalize: (data) => globalNormalize(frames(data), config, mean, std).data, reset() {} };
  }
  return { features, normalizer };
}
