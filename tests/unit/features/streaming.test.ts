import { describe, expect, it } from 'vitest';
import { SpeechFaceError } from '../../../src/errors.ts';
import {
  CausalNormalizer,
  causalNormalize,
  computeFeatures,
  type FeatureFrames,
  globalNormalize,
  parseFeatureConfig,
  StreamingFeatureExtractor,
} from '../../../src/features/index.ts';
import { readGoldenFeatures } from './goldenFiles.ts';
import { randomChunkSizes, speechLike, whiteNoise } from './testSignals.ts';

function concatenate(parts: FeatureFrames[], dimension: number): FeatureFrames {
  const frames = parts.reduce((sum, part) => sum + part.frames, 0);
  const data = new Float32Array(frames * dimension);
  let offset = 0;
  for (const part of parts) {
    data.set(part.data, offset);
    offset += part.data.length;
  }
  return { frames, dimension, data };
}

function expectSameFrames(actual: FeatureFrames, expected: FeatureFrames, tolerance: number): void {
  expect(actual.frames).toBe(expected.frames);
  expect(actual.dimension).toBe(expected.dimension);
  let worst = 0;
  expected.data.forEach((value, i) => (worst = Math.max(worst, Math.abs((actual.data[i] ?? NaN) - value))));
  expect(worst).toBeLessThanOrEqual(tolerance);
}

describe.each(['paper', 'default'] as const)('StreamingFeatureExtractor, %s preset', (preset) => {
  const config = parseFeatureConfig(readGoldenFeatures(preset));
  const signal = speechLike(config.sampleRateHz, 1.3);
  const batch = computeFeatures(signal, config);

  it('gives the batch frames exactly for random chunkings (sizes 0 to 7, 0 to 300, 0 to 5000)', () => {
    expect(batch.frames).toBeGreaterThan(100);
    for (const [seed, maxChunk] of [
      [1, 7],
      [2, 300],
      [3, 5000],
    ] as const) {
      const extractor = new StreamingFeatureExtractor(config);
      const parts: FeatureFrames[] = [];
      let position = 0;
      for (const size of randomChunkSizes(signal.length, seed, maxChunk)) {
        parts.push(extractor.push(signal.subarray(position, position + size)));
        position += size;
      }
      parts.push(extractor.flush());
      // The same float64 arithmetic in the same order: identical float32 results.
      expectSameFrames(concatenate(parts, batch.dimension), batch, 0);
    }
  });

  it('starts a new signal after reset', () => {
    const extractor = new StreamingFeatureExtractor(config);
    extractor.push(whiteNoise(3000, 1, 0.5));
    extractor.reset();
    expectSameFrames(extractor.push(signal), batch, 0);
  });

  it('never gives a non-finite feature, even for silence and full-scale square waves', () => {
    const length = Math.round(config.sampleRateHz);
    const square = Float32Array.from({ length }, (_, n) => (Math.floor(n / 20) % 2 ? 1 : -1));
    for (const samples of [new Float32Array(length), square]) {
      computeFeatures(samples, config).data.forEach((value) => expect(Number.isFinite(value)).toBe(true));
    }
  });

  it('gives no frames for a signal shorter than one window', () => {
    expect(computeFeatures(new Float32Array(config.windowLengthSamples - 1), config).frames).toBe(0);
  });

  it('refuses NaN samples with a typed error naming the sample', () => {
    const bad = new Float32Array(500);
    bad[321] = NaN;
    expect(() => computeFeatures(bad, config)).toThrow(SpeechFaceError);
    expect(() => computeFeatures(bad, config)).toThrow(/^NON_FINITE_SAMPLES: sample 321 is NaN/);
    const extractor = new StreamingFeatureExtractor(config);
    extractor.push(new Float32Array(1000));
    expect(() => extractor.push(bad)).toThrow(/sample 1321 is NaN/);
  });
});

describe('CausalNormalizer', () => {
  const config = parseFeatureConfig(readGoldenFeatures('default'));
  const raw = computeFeatures(speechLike(config.sampleRateHz, 1.0), config);
  const priorMean = Array.from({ length: raw.dimension }, (_, d) => d - 10);
  const priorStd = Array.from({ length: raw.dimension }, (_, d) => 1 + d / 10);

  it('gives the batch result when fed in chunks of frames', () => {
    const batch = causalNormalize(raw, config, priorMean, priorStd);
    const normalizer = new CausalNormalizer(config, priorMean, priorStd);
    const parts: FeatureFrames[] = [];
    let frame = 0;
    for (const size of randomChunkSizes(raw.frames, 7, 9)) {
      const data = raw.data.subarray(frame * raw.dimension, (frame + size) * raw.dimension);
      parts.push(normalizer.normalize({ frames: size, dimension: raw.dimension, data }));
      frame += size;
    }
    expectSameFrames(concatenate(parts, raw.dimension), batch, 0);
  });

  it('follows the update equations: the first frame against the prior alone', () => {
    const alpha = Math.exp(-(config.hopLengthSamples / config.sampleRateHz) / config.normalization.timeConstantSeconds);
    const weight0 = (config.normalization.priorWeightSeconds * config.sampleRateHz) / config.hopLengthSamples;
    const out = causalNormalize(raw, config, priorMean, priorStd);
    const x = raw.data[0] ?? NaN;
    const weight = alpha * weight0 + 1;
    const mean = (priorMean[0] ?? NaN) + (x - (priorMean[0] ?? NaN)) / weight;
    const scatter = alpha * (priorStd[0] ?? NaN) ** 2 * weight0 + (x - (priorMean[0] ?? NaN)) * (x - mean);
    expect(out.data[0]).toBeCloseTo((x - mean) / Math.sqrt(scatter / weight), 5);
  });

  it('sends a constant feature to 0 with no NaN (the std floor)', () => {
    const constant = { frames: 50, dimension: 2, data: new Float32Array(100).fill(3) };
    const out = new CausalNormalizer(config, [3, 3], [0, 0]).normalize(constant);
    out.data.forEach((value) => expect(value).toBe(0));
  });

  it('refuses statistics of the wrong length, naming the fix', () => {
    expect(() => new CausalNormalizer(config, [0, 0], [1])).toThrow(/^INVALID_NORMALIZATION: .*Fix: check the sidecar/);
    expect(() => new CausalNormalizer(config, [0, 0], [1, 1]).normalize(raw)).toThrow(/featureDimension/);
  });
});

describe('globalNormalize', () => {
  it('computes (x − mean) / max(std, stdFloor)', () => {
    const config = parseFeatureConfig(readGoldenFeatures('paper'));
    const out = globalNormalize({ frames: 1, dimension: 2, data: Float32Array.of(3, 5) }, config, [1, 5], [2, 0]);
    expect([...out.data]).toEqual([1, 0]);
  });
});
