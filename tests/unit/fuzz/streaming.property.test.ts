// Property-based tests (fast-check, fixed seeds) of the two streaming stages every entry point shares: the
// resampler and the feature extractor give exactly their batch result for any signal cut into any chunks, and
// only finite numbers.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { resample } from '../../../src/audio/resample/resample.ts';
import { StreamingResampler } from '../../../src/audio/resample/StreamingResampler.ts';
import { computeFeatures, parseFeatureConfig, StreamingFeatureExtractor } from '../../../src/features/index.ts';
import { readSidecarFeatures } from '../features/goldenFiles.ts';

const RATES_HZ = [8000, 8040, 11025, 16000, 22050, 32000, 44100, 48000, 96000];

/** A finite signal in [−1, 1] (subnormals and ±0 included) with cut points: the chunks it is pushed in. */
function chunkedSignal(maxLength: number) {
  return fc
    .float32Array({ maxLength, min: -1, max: 1, noNaN: true })
    .chain((signal) =>
      fc.tuple(fc.constant(signal), fc.uniqueArray(fc.integer({ min: 0, max: signal.length }), { maxLength: 12 })),
    )
    .map(([signal, cuts]) => {
      const bounds = [0, ...cuts.sort((a, b) => a - b), signal.length];
      return { signal, chunks: bounds.slice(1).map((end, i) => signal.subarray(bounds[i], end)) };
    });
}

describe('the streaming resampler, any rates and chunking', () => {
  it('gives resample() exactly, ceil(n · to / from) samples, all finite', () => {
    fc.assert(
      fc.property(
        fc.constantFrom(...RATES_HZ),
        fc.constantFrom(...RATES_HZ),
        chunkedSignal(3000),
        (fromHz, toHz, { signal, chunks }) => {
          const batch = resample(signal, fromHz, toHz);
          expect(batch.length).toBe(Math.ceil((signal.length * toHz) / fromHz));
          const resampler = new StreamingResampler(fromHz, toHz);
          const streamed: number[] = [];
          for (const chunk of chunks) {
            const output = new Float32Array(resampler.maxOutputLength(chunk.length));
            streamed.push(...output.subarray(0, resampler.process(chunk, output)));
          }
          const tail = new Float32Array(resampler.maxFlushLength());
          streamed.push(...tail.subarray(0, resampler.flush(tail)));
          expect(streamed.length).toBe(batch.length);
          expect(Float32Array.from(streamed)).toEqual(batch);
          expect(batch.every(Number.isFinite)).toBe(true);
        },
      ),
      { seed: 11, numRuns: 150 },
    );
  });
});

describe.each(['default', 'paper'] as const)('the %s features, any finite signal and chunking', (preset) => {
  const config = parseFeatureConfig(readSidecarFeatures(preset));

  it('give the batch frames exactly, all finite', () => {
    fc.assert(
      fc.property(chunkedSignal(6000), ({ signal, chunks }) => {
        const batch = computeFeatures(signal, config);
        expect(batch.data.every(Number.isFinite)).toBe(true);
        const extractor = new StreamingFeatureExtractor(config);
        const streamed: number[] = [];
        for (const chunk of chunks) streamed.push(...extractor.push(chunk).data);
        streamed.push(...extractor.flush().data);
        expect(Float32Array.from(streamed)).toEqual(batch.data);
      }),
      { seed: 12, numRuns: 40 },
    );
  });

  it('are finite for extreme signals: square waves at ±1, DC, subnormals, near-silence', () => {
    const extreme = fc.oneof(
      fc.record({ kind: fc.constant('square'), period: fc.integer({ min: 1, max: 400 }) }),
      fc.record({ kind: fc.constant('dc'), level: fc.float({ min: -1, max: 1, noNaN: true }) }),
      fc.record({ kind: fc.constant('tiny'), level: fc.constantFrom(1e-45, 1e-38, 1e-20, 1e-9) }),
    );
    fc.assert(
      fc.property(extreme, fc.integer({ min: 0, max: 5000 }), (shape, length) => {
        const signal = Float32Array.from({ length }, (_, n) => {
          if (shape.kind === 'square') return Math.floor(n / shape.period) % 2 ? 1 : -1;
          if (shape.kind === 'dc') return shape.level;
          return n % 3 === 0 ? shape.level : -shape.level;
        });
        expect(computeFeatures(signal, config).data.every(Number.isFinite)).toBe(true);
      }),
      { seed: 13, numRuns: 40 },
    );
  });
});
