import { describe, expect, it } from 'vitest';
import { resample, SCIPY_RESAMPLE_POLY_SPEC } from '../../../src/audio/index.ts';
import { readFeatureGoldens, readWavFixture } from '../features/goldenFiles.ts';

// The paper preset's golden samples are the 16 kHz fixture clip resampled to 8040 Hz by the training package
// (scipy.signal.resample_poly, float64, clipped to [−1, 1], stored as float32): the scipy-compatible spec must reproduce them.
describe('resample with SCIPY_RESAMPLE_POLY_SPEC', () => {
  const { samples: clip, sampleRateHz } = readWavFixture('audio/grid-s1-bbaf3s.wav');
  const goldens = readFeatureGoldens().filter((golden) => golden.preset === 'paper');

  it.each([
    ['speech', clip],
    // golden.py: the clip from 0.7 s to 1.7 s, ×4, clipped to [−1, 1]
    [
      'clipped',
      clip
        .slice(Math.floor(0.7 * sampleRateHz), Math.floor(1.7 * sampleRateHz))
        .map((x) => Math.min(1, Math.max(-1, 4 * x))),
    ],
  ] as const)('equals the training side resampling of the %s golden to float32 rounding', (signal, input) => {
    const golden = goldens.find((candidate) => candidate.signal === signal);
    expect(golden, `features-paper-${signal}.json`).toBeDefined();
    const expected = golden?.samples ?? new Float32Array(0);
    // golden.py clips the resampled signal to [−1, 1] (resampling overshoots full scale a little).
    const actual = resample(input, sampleRateHz, 8040, SCIPY_RESAMPLE_POLY_SPEC).map((x) =>
      Math.min(1, Math.max(-1, x)),
    );
    expect(actual.length).toBe(expected.length);
    let worst = 0;
    expected.forEach((value, i) => (worst = Math.max(worst, Math.abs((actual[i] ?? NaN) - value))));
    expect(worst).toBeLessThan(1e-7); // measured: 0 (bit-identical float32)
  });
});
