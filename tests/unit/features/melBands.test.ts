import { describe, expect, it } from 'vitest';
import { SpeechFaceError } from '../../../src/errors.ts';
import {
  checkSamples,
  hammingWindow,
  hzToMel,
  logMelDb,
  type MelConfig,
  melFilterbank,
  melToHz,
  powerSpectrum,
  RealFft,
  windowEnergy,
} from '../../../src/features/index.ts';
import { randomGenerator } from './testSignals.ts';

const MEL: MelConfig = { bandCount: 24, lowHz: 60, highHz: 7600, melScale: 'htk', powerFloor: 1e-10 };

describe('mel scale and filterbank', () => {
  it('uses the HTK mel scale: 1000 Hz is 1000 mel, and back', () => {
    expect(hzToMel(1000)).toBeCloseTo(1000, 0);
    for (const hz of [0, 60, 440, 7600]) expect(melToHz(hzToMel(hz))).toBeCloseTo(hz, 9);
  });

  it('has triangles that rise and fall linearly between edges equally spaced in mel, peak ≤ 1, zero outside', () => {
    const fftSize = 512;
    const weights = melFilterbank(MEL, fftSize, 16000);
    const bins = fftSize / 2 + 1;
    const step = (hzToMel(7600) - hzToMel(60)) / 25;
    for (const band of [0, 11, 23]) {
      const lowerHz = melToHz(hzToMel(60) + band * step);
      const upperHz = melToHz(hzToMel(60) + (band + 2) * step);
      let peak = 0;
      for (let k = 0; k < bins; k++) {
        const hz = (k * 16000) / fftSize;
        const weight = weights[band * bins + k] ?? NaN;
        if (hz <= lowerHz || hz >= upperHz) expect(weight).toBe(0);
        else expect(weight).toBeGreaterThan(0);
        peak = Math.max(peak, weight);
      }
      expect(peak).toBeLessThanOrEqual(1);
      expect(peak).toBeGreaterThan(0.8); // the bin nearest the centre
    }
  });

  it('gives the floor in dB for silence and 10·log10(σ²·Σ weights) for white noise on average', () => {
    const fftSize = 512;
    const weights = melFilterbank(MEL, fftSize, 16000);
    const out = new Float64Array(MEL.bandCount);
    logMelDb(new Float64Array(fftSize / 2 + 1), weights, MEL, out);
    out.forEach((value) => expect(value).toBe(-100));
    // Flat power spectrum σ² = 0.01: band b gets 0.01·Σ_k W[b, k].
    logMelDb(new Float64Array(fftSize / 2 + 1).fill(0.01), weights, MEL, out);
    const bins = fftSize / 2 + 1;
    let weightSum = 0;
    for (let k = 0; k < bins; k++) weightSum += weights[5 * bins + k] ?? NaN;
    expect(out[5]).toBeCloseTo(10 * Math.log10(0.01 * weightSum), 10);
  });
});

describe('powerSpectrum', () => {
  it('is normalised by the window energy: white noise of variance σ² gives σ² per bin on average', () => {
    const random = randomGenerator(21);
    const window = hammingWindow(400);
    const energy = windowEnergy(window);
    const fft = new RealFft(512);
    const average = new Float64Array(257);
    const trials = 400;
    const sigma = 0.1;
    for (let trial = 0; trial < trials; trial++) {
      // Uniform noise on [−a, a] has variance a²/3.
      const frame = window.map((w) => w * sigma * Math.sqrt(3) * (2 * random() - 1));
      powerSpectrum(frame, fft, energy).forEach((value, k) => (average[k] = (average[k] ?? 0) + value / trials));
    }
    let mean = 0;
    for (let k = 10; k < 247; k++) mean += (average[k] ?? NaN) / 237;
    expect(mean / sigma ** 2).toBeCloseTo(1, 1);
  });
});

describe('checkSamples', () => {
  it('names a non-finite sample, and an out-of-range one when asked to check the range', () => {
    expect(() => checkSamples(Float32Array.of(0, Infinity), { firstIndex: 10 })).toThrow(/sample 11 is Infinity/);
    expect(() => checkSamples(Float32Array.of(0, 1.5))).not.toThrow();
    expect(() => checkSamples(Float32Array.of(0, 1.5), { checkRange: true })).toThrow(SpeechFaceError);
    expect(() => checkSamples(Float32Array.of(0, NaN))).toThrow(/^NON_FINITE_SAMPLES: /);
    expect(() => checkSamples(Float32Array.of(0), { sampleRateHz: 192000, label: 'x.wav' })).toThrow(
      /^UNSUPPORTED_SAMPLE_RATE: x\.wav has sample rate 192000 Hz/,
    );
    expect(() => checkSamples([0, 1] as unknown as Float32Array)).toThrow(/^INVALID_SAMPLE_TYPE: .*got Array/);
    expect(() => checkSamples(Float32Array.of(0, 1.5), { checkRange: true })).toThrow(/^SAMPLES_OUT_OF_RANGE: /);
    expect(() => checkSamples(Float32Array.of(0, 1.5), { checkRange: true })).toThrow(/divide by 32768/);
  });
});
