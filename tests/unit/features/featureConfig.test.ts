import { describe, expect, it } from 'vitest';
import { featureDimension, featureNames, parseFeatureConfig } from '../../../src/features/index.ts';
import { SpeechFaceError } from '../../../src/errors.ts';
import { readSidecarFeatures } from './goldenFiles.ts';

function withChange(json: unknown, change: (copy: Record<string, any>) => void): unknown {
  const copy = structuredClone(json) as Record<string, any>;
  change(copy);
  return copy;
}

describe('parseFeatureConfig', () => {
  it('reads the paper preset written by the Python package: 8 LPCC + 8 RASTA-PLP + f0 + energy = 18', () => {
    const config = parseFeatureConfig(readSidecarFeatures('paper'));
    expect(config).toMatchObject({ sampleRateHz: 8040, windowLengthSamples: 156, hopLengthSamples: 90 });
    expect(featureDimension(config)).toBe(18);
    expect(featureNames(config).slice(7, 10)).toEqual(['lpcc8', 'rplp1', 'rplp2']);
    expect(featureNames(config).slice(-2)).toEqual(['f0', 'energy']);
  });

  it('reads the default preset: 24 log mel + 12 RASTA-PLP + f0 + voicing + energy = 39', () => {
    const config = parseFeatureConfig(readSidecarFeatures('default'));
    expect(config.lpc).toBeNull();
    expect(featureDimension(config)).toBe(39);
    expect(featureNames(config).slice(-3)).toEqual(['f0', 'voicing', 'energy']);
  });

  it('names a field this runtime does not know', () => {
    const json = withChange(readSidecarFeatures('paper'), (c) => (c['rastaPlp'].newKnob = 1));
    expect(() => parseFeatureConfig(json)).toThrow(SpeechFaceError);
    expect(() => parseFeatureConfig(json)).toThrow(/^INVALID_FEATURE_CONFIG: /);
    expect(() => parseFeatureConfig(json)).toThrow(
      /features\.rastaPlp has fields this runtime does not implement: newKnob/,
    );
  });

  it('names a value this runtime does not implement', () => {
    const json = withChange(readSidecarFeatures('default'), (c) => (c['pitch'].method = 'crepe'));
    expect(() => parseFeatureConfig(json)).toThrow(
      /features\.pitch\.method is "crepe": this runtime implements only 'yin'/,
    );
  });

  it('names a missing field, a wrong type and an impossible value', () => {
    const base = readSidecarFeatures('paper');
    expect(() => parseFeatureConfig(withChange(base, (c) => delete c['fftSize']))).toThrow(/lacks fields fftSize/);
    expect(() => parseFeatureConfig(withChange(base, (c) => (c['hopLengthSamples'] = '90')))).toThrow(
      /hopLengthSamples must be an integer/,
    );
    expect(() => parseFeatureConfig(withChange(base, (c) => (c['fftSize'] = 128)))).toThrow(
      /fftSize \(128\) must be ≥/,
    );
    expect(() => parseFeatureConfig(withChange(base, (c) => (c['fftSize'] = 300)))).toThrow(/power-of-two/);
  });

  it('refuses another format version and a non-object', () => {
    expect(() => parseFeatureConfig(withChange(readSidecarFeatures('paper'), (c) => (c['formatVersion'] = 2)))).toThrow(
      /formatVersion is 2/,
    );
    expect(() => parseFeatureConfig(null)).toThrow(/must be a JSON object/);
  });
});
