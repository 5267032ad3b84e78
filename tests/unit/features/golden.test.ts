import { describe, expect, it } from 'vitest';
import {
  causalNormalize,
  computeFeatures,
  featureNames,
  globalNormalize,
  parseFeatureConfig,
  StreamingFeatureExtractor,
  type FeatureFrames,
} from '../../../src/features/index.ts';
import { readFeatureGoldens } from './goldenFiles.ts';
import { randomChunkSizes } from './testSignals.ts';

const goldens = readFeatureGoldens();

/**
 * The worst coefficient of `actual` against `expected` [frames, dimension] under the golden README's rule
 * |ts − golden| ≤ relative·|golden| + absolute, as a ratio (≤ 1 passes), with where it happened.
 */
function worstRatio(
  actual: Float32Array,
  expected: Float32Array,
  dimension: number,
  names: string[],
  tolerance: { relative: number; absolute: number },
) {
  let worst = { ratio: 0, frame: -1, feature: '', actual: 0, expected: 0 };
  expected.forEach((value, i) => {
    const got = actual[i] ?? NaN;
    const ratio = Math.abs(got - value) / (tolerance.relative * Math.abs(value) + tolerance.absolute);
    if (!(ratio <= worst.ratio)) {
      worst = {
        ratio,
        frame: Math.floor(i / dimension),
        feature: names[i % dimension] ?? '?',
        actual: got,
        expected: value,
      };
    }
  });
  return worst;
}

describe('golden vectors of the Python reference (tests/fixtures/golden)', () => {
  it('are present: paper and default × speech, silence, white noise, sine sweep, clipped', () => {
    expect(goldens.map((golden) => `${golden.preset}-${golden.signal}`).sort()).toEqual(
      ['paper', 'default']
        .flatMap((preset) => ['clipped', 'silence', 'sine-sweep', 'speech', 'white-noise'].map((s) => `${preset}-${s}`))
        .sort(),
    );
  });

  describe.each(goldens.map((golden) => [golden.file, golden] as const))('%s', (_, golden) => {
    const config = parseFeatureConfig(golden.features);
    const names = featureNames(config);
    const { mean, std } = golden.normalization;
    const raw = computeFeatures(golden.samples, config);
    const check = (actual: FeatureFrames, expected: Float32Array) => {
      expect(actual.frames).toBe(golden.frameCount);
      expect(actual.dimension).toBe(golden.featureDimension);
      const worst = worstRatio(actual.data, expected, actual.dimension, names, golden.tolerance);
      expect(worst.ratio, `worst coefficient ${JSON.stringify(worst)}`).toBeLessThanOrEqual(1);
    };

    it('has the same feature names and frame count', () => {
      expect(names).toEqual(golden.featureNames);
      expect(raw.frames).toBe(golden.frameCount);
    });

    it('matches the raw features to the stated tolerance', () => check(raw, golden.raw));

    it('matches them streamed in random chunks', () => {
      const extractor = new StreamingFeatureExtractor(config);
      const data = new Float32Array(raw.data.length);
      let position = 0;
      let offset = 0;
      for (const size of randomChunkSizes(golden.samples.length, 17, 2000)) {
        const part = extractor.push(golden.samples.subarray(position, position + size));
        data.set(part.data, offset);
        offset += part.data.length;
        position += size;
      }
      check({ frames: offset / raw.dimension, dimension: raw.dimension, data }, golden.raw);
    });

    it('matches the causal normaliser output', () =>
      check(causalNormalize(raw, config, mean, std), golden.causalNormalized));

    it('matches the global normaliser output', () =>
      check(globalNormalize(raw, config, mean, std), golden.globalNormalized));
  });
});
