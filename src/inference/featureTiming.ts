// The three FeatureConfig fields the window arithmetic needs, read from a sidecar's `features`
// (training/speechface_training/features/config.py names them sampleRateHz, windowSamples, hopSamples).
import { SpeechFaceError } from '../errors.ts';
import type { FeatureTiming } from './frameTiming.ts';

export function featureTimingFromConfig(features: Record<string, unknown>, label = 'the sidecar'): FeatureTiming {
  const integer = (field: 'sampleRateHz' | 'windowSamples' | 'hopSamples'): number => {
    const value = features[field];
    if (typeof value !== 'number' || !Number.isInteger(value) || value <= 0)
      throw new SpeechFaceError(
        'MODEL_INCOMPATIBLE',
        `${label}: "features.${field}" must be a positive integer, got ${JSON.stringify(value)}`,
      );
    return value;
  };
  return {
    sampleRateHz: integer('sampleRateHz'),
    windowSamples: integer('windowSamples'),
    hopSamples: integer('hopSamples'),
  };
}
