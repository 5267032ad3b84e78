import { describe, expect, it } from 'vitest';
import {
  maxYinLag,
  minYinLag,
  parseFeatureConfig,
  yinNormalizedDifference,
  yinPick,
} from '../../../src/features/index.ts';
import { readGoldenFeatures } from './goldenFiles.ts';
import { whiteNoise } from './testSignals.ts';

const config = parseFeatureConfig(readGoldenFeatures('default'));
const fs = config.sampleRateHz;

function estimate(signal: (n: number) => number) {
  const maxLag = maxYinLag(config);
  const history = maxLag + 1;
  const frame = Float64Array.from({ length: history + config.windowLengthSamples }, (_, i) => signal(i));
  const normalized = yinNormalizedDifference(frame, config.windowLengthSamples, maxLag, new Float64Array(maxLag + 2));
  return yinPick(normalized, -20, config.pitch, fs, minYinLag(config), maxLag);
}

describe('YIN', () => {
  it.each([80, 123.4, 220, 450])('finds the F0 of a %f Hz harmonic tone within 0.5 %%', (f0Hz) => {
    const result = estimate(
      (n) => 0.3 * Math.sin((2 * Math.PI * f0Hz * n) / fs) + 0.2 * Math.sin((4 * Math.PI * f0Hz * n) / fs + 1),
    );
    expect(result.voiced).toBe(true);
    expect(Math.abs(result.f0Hz / f0Hz - 1)).toBeLessThan(0.005);
    expect(result.periodicity).toBeGreaterThan(0.9);
  });

  it('calls white noise unvoiced', () => {
    const noise = whiteNoise(1000, 9, 0.3);
    expect(estimate((n) => noise[n] ?? 0).voiced).toBe(false);
  });

  it('calls digital silence unvoiced, with d′ = 1 everywhere', () => {
    const result = estimate(() => 0);
    expect(result.voiced).toBe(false);
    expect(result.periodicity).toBe(0);
  });
});
