// The sidecar's feature configuration, checked against what this runtime computes: apart from the feature code
// (modelFeatures.ts), so that loading a model does not pull the extractor into the page's first chunk.
import { SpeechFaceError, isSpeechFaceError } from '../errors.ts';
import { featureDimension, parseFeatureConfig, type FeatureConfig } from '../features/featureConfig.ts';
import type { ModelSidecar } from './sidecar.ts';

/** Parses the sidecar's FeatureConfig; throws MODEL_INCOMPATIBLE naming what this runtime does not implement. */
export function modelFeatureConfig(sidecar: ModelSidecar, label = 'the sidecar'): FeatureConfig {
  let config: FeatureConfig;
  try {
    config = parseFeatureConfig(sidecar.features);
  } catch (error) {
    const problem = isSpeechFaceError(error) ? error.problem : String(error);
    throw new SpeechFaceError('MODEL_INCOMPATIBLE', `${label}: ${problem}`, { cause: error });
  }
  const dimension = featureDimension(config);
  if (dimension !== sidecar.featureDimension)
    throw new SpeechFaceError(
      'MODEL_INCOMPATIBLE',
      `${label}: its feature configuration gives ${dimension} features per frame but featureDimension is ${sidecar.featureDimension}`,
    );
  return config;
}
