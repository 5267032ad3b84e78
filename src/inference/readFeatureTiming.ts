// The three FeatureConfig fields the window arithmetic needs, read from a sidecar's `features`. config.py
// (`FeatureConfig.to_dict()`) names them sampleRateHz, windowLengthSamples, hopLengthSamples; the shorter
// windowSamples / hopSamples of docs/contract.md are accepted too.
import { SpeechFaceError } from '../errors.ts';
import type { FeatureTiming } from './windowTiming.ts';

export function readFeatureTiming(features: Record<string, unknown>, label = 'the sidecar'): FeatureTiming {
  const integer = (...fields: string[]): number => {
    const field = fields.find((name) => features[name] !== undefined) ?? fields[0]!;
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
    windowSamples: integer('windowLengthSamples', 'windowSamples'),
    hopSamples: integer('hopLengthSamples', 'hopSamples'),
  };
}
