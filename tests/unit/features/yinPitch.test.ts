import { describe, expect, it } from 'vitest';
import {
  maxYinLag,
  minYinLag,
  parseFeatureConfig,
  yinNormalizedDifference,
  YinDifference,
  yinPick,
} from '../../../src/features/index.ts';
import { readGoldenFeatures } from './goldenFiles.ts';
import { speechLike, whiteNoise } from './testSignals.ts';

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

describe('YinDifference (the FFT form of steps 1–2)', () => {
  const maxLag = maxYinLag(config);
  const windowLength = config.windowLengthSamples;
  const frameLength = maxLag + 1 + windowLength;
  const both = (frame: Float64Array) => ({
    direct: yinNormalizedDifference(frame, windowLength, maxLag, new Float64Array(maxLag + 2)),
    fft: new YinDifference(windowLength, maxLag).normalizedDifference(frame, new Float64Array(maxLag + 2)),
  });

  it("gives the direct sums' d′ to 1e-6 on every frame of a speech-like signal", () => {
    const signal = speechLike(fs, 1);
    const yin = new YinDifference(windowLength, maxLag);
    const fast = new Float64Array(maxLag + 2);
    const direct = new Float64Array(maxLag + 2);
    let worst = 0;
    for (let start = 0; start + frameLength <= signal.length; start += config.hopLengthSamples) {
      const frame = Float64Array.from(signal.subarray(start, start + frameLength));
      yin.normalizedDifference(frame, fast);
      yinNormalizedDifference(frame, windowLength, maxLag, direct);
      direct.forEach((value, lag) => (worst = Math.max(worst, Math.abs(value - (fast[lag] ?? NaN)))));
    }
    expect(worst).toBeLessThan(1e-6);
  });

  it('gives exactly d′ = 1 where the frame and its lagged windows are digital silence after loud history', () => {
    const frame = new Float64Array(frameLength);
    frame.fill(0.9, 0, 100); // loud samples only at the far end of the history
    const { direct, fft } = both(frame);
    const silentLags = maxLag + 1 - 100; // lags whose window [−τ, W − τ) misses the loud samples
    for (let lag = 0; lag <= silentLags; lag++) expect(fft[lag]).toBe(1);
    direct.forEach((value, lag) => expect(Math.abs(value - (fft[lag] ?? NaN))).toBeLessThan(1e-6));
  });

  it("gives the direct sums' d′ exactly on a frame and history of digital silence", () => {
    const { direct, fft } = both(new Float64Array(frameLength));
    expect(Array.from(fft)).toEqual(Array.from(direct));
  });

  it('reads a frame with a longer history than it needs from its end', () => {
    const signal = speechLike(fs, 0.2);
    const long = Float64Array.from(signal.subarray(0, frameLength + 50));
    const { direct, fft } = both(long);
    direct.forEach((value, lag) => expect(Math.abs(value - (fft[lag] ?? NaN))).toBeLessThan(1e-6));
  });
});
