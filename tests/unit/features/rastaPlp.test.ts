import { describe, expect, it } from 'vitest';
import {
  barkToHz,
  bandsToAutocorrelation,
  autocorrelationWeights,
  createRastaState,
  criticalBandCurve,
  equalLoudness,
  hzToBark,
  rastaFilterFrame,
  type RastaPlpConfig,
} from '../../../src/features/index.ts';

const RASTA: RastaPlpConfig = {
  bandCount: 3,
  lowHz: 0,
  highHz: 4020,
  barkScale: 'hermansky',
  maskingCurve: 'hermansky1990',
  logFloor: 1e-10,
  rastaNumerator: [0.2, 0.1, 0, -0.1, -0.2],
  rastaPole: 0.94,
  equalLoudness: 'hermansky1990',
  compressionExponent: 0.33,
  order: 2,
  cepstrumCount: 2,
  lifterExponent: 0,
  autocorrelationFloor: 1e-9,
};

describe('Bark scale and masking curve', () => {
  it('converts Hz to Bark (6·asinh(f/600)) and back', () => {
    expect(hzToBark(600)).toBeCloseTo(6 * Math.asinh(1), 14);
    for (const hz of [0, 100, 1000, 4020, 8000]) expect(barkToHz(hzToBark(hz))).toBeCloseTo(hz, 9);
  });

  it('has the trapezoid of Hermansky 1990: flat within ±0.5 Bark, 25 dB/Bark below, 10 dB/Bark above', () => {
    expect(criticalBandCurve(0)).toBe(1);
    expect(criticalBandCurve(-1)).toBeCloseTo(10 ** -1.25, 14);
    expect(criticalBandCurve(1.5)).toBeCloseTo(0.1, 14);
    expect(criticalBandCurve(-1.31)).toBe(0);
    expect(criticalBandCurve(2.51)).toBe(0);
  });

  it('has an equal-loudness curve that is 0 at DC and tends to 1 at high frequencies', () => {
    expect(equalLoudness(0)).toBe(0);
    expect(equalLoudness(1e6)).toBeCloseTo(1, 4);
    expect(equalLoudness(1000)).toBeLessThan(equalLoudness(3000));
  });
});

describe('rastaFilterFrame', () => {
  it('starts at 0 and stays at 0 for constant log bands (the numerator sums to 0)', () => {
    const state = createRastaState(3);
    const out = new Float64Array(3);
    for (let t = 0; t < 10; t++) {
      rastaFilterFrame(Float64Array.of(-3, 0, 2), RASTA, state, out);
      out.forEach((value) => expect(value).toBeCloseTo(0, 14));
    }
  });

  it('answers a step with the FIR taps, then decays by the pole', () => {
    const state = createRastaState(3);
    const out = new Float64Array(3);
    rastaFilterFrame(Float64Array.of(0, 0, 0), RASTA, state, out);
    // A step of 1 at t = 1: R[t] = Σ_j n_j·step[t−j] + 0.94·R[t−1].
    const expected: number[] = [];
    let previous = 0;
    for (let t = 1; t <= 8; t++) {
      let fir = 0;
      for (let j = 0; j < 5; j++) fir += t - j >= 1 ? (RASTA.rastaNumerator[j] ?? 0) : 0;
      previous = fir + 0.94 * previous;
      expected.push(previous);
    }
    for (const value of expected) {
      rastaFilterFrame(Float64Array.of(1, 1, 1), RASTA, state, out);
      expect(out[1]).toBeCloseTo(value, 14);
    }
  });
});

describe('bandsToAutocorrelation', () => {
  it('gives r[0] = the mean of the symmetric spectrum and r[k] of a cosine-shaped spectrum at lag 1', () => {
    // C[m] = 1 + cos(π m/(M−1)): the spectrum of r = [1, 1/2, 0, …].
    const bands = 9;
    const spectrum = Float64Array.from({ length: bands }, (_, m) => 1 + Math.cos((Math.PI * m) / (bands - 1)));
    const r = bandsToAutocorrelation(spectrum, autocorrelationWeights(bands, 3), new Float64Array(4));
    expect(r[0]).toBeCloseTo(1, 14);
    expect(r[1]).toBeCloseTo(0.5, 14);
    expect(r[2]).toBeCloseTo(0, 14);
    expect(r[3]).toBeCloseTo(0, 14);
  });
});
