import { describe, expect, it } from 'vitest';
import {
  autocorrelation,
  ComplexFft,
  frameCount,
  hammingWindow,
  levinsonDurbin,
  logEnergyDb,
  lpcToCepstrum,
  preEmphasize,
  RealFft,
} from '../../../src/features/index.ts';
import { randomGenerator } from './testSignals.ts';

describe('frameCount', () => {
  it('counts complete frames only, as the contract states', () => {
    expect(frameCount(155, 156, 90)).toBe(0);
    expect(frameCount(156, 156, 90)).toBe(1);
    expect(frameCount(245, 156, 90)).toBe(1);
    expect(frameCount(246, 156, 90)).toBe(2);
    expect(frameCount(16000, 400, 160)).toBe(98);
  });
});

describe('hammingWindow', () => {
  it('is the symmetric Hamming window: 0.08 at both ends, 1 at the centre of an odd length', () => {
    const window = hammingWindow(157);
    expect(window[0]).toBeCloseTo(0.08, 15);
    expect(window[156]).toBeCloseTo(0.08, 15);
    expect(window[78]).toBeCloseTo(1, 15);
    expect(window[10]).toBeCloseTo(window[146] ?? NaN, 15);
  });
});

describe('preEmphasize', () => {
  it('subtracts alpha times the previous sample, with the given sample before the start', () => {
    const out = preEmphasize(Float32Array.of(1, 0.5, -0.25), 0.97, 0.5);
    expect([...out].map((v) => Number(v.toFixed(12)))).toEqual([1 - 0.485, 0.5 - 0.97, -0.25 - 0.485]);
  });
});

describe('logEnergyDb', () => {
  it('gives 20·log10(A) − 3.01 dB for a sine over whole periods, and the floor for silence', () => {
    const sine = Float64Array.from({ length: 800 }, (_, n) => 0.5 * Math.sin((2 * Math.PI * n) / 80));
    expect(logEnergyDb(sine, 0, 800, -100)).toBeCloseTo(20 * Math.log10(0.5) - 10 * Math.log10(2), 10);
    expect(logEnergyDb(new Float64Array(100), 0, 100, -100)).toBe(-100);
  });
});

/** The naive DFT, X[k] = Σ_n x[n]·e^{−2πikn/N}: [real, imaginary]. */
function naiveDft(real: Float64Array, imaginary: Float64Array): [Float64Array, Float64Array] {
  const size = real.length;
  const outReal = new Float64Array(size);
  const outImaginary = new Float64Array(size);
  for (let k = 0; k < size; k++) {
    for (let n = 0; n < size; n++) {
      const angle = (-2 * Math.PI * ((k * n) % size)) / size;
      outReal[k]! += real[n]! * Math.cos(angle) - imaginary[n]! * Math.sin(angle);
      outImaginary[k]! += real[n]! * Math.sin(angle) + imaginary[n]! * Math.cos(angle);
    }
  }
  return [outReal, outImaginary];
}

describe('ComplexFft', () => {
  // Odd and even counts of radix-2 stages (the transform does them two at a time), up to YIN's 1024.
  it.each([1, 2, 4, 8, 32, 64, 512, 1024])(
    'gives a naive DFT of a complex signal of size %i, and its inverse gives size × the signal back',
    (size) => {
      const random = randomGenerator(8 + size);
      const fft = new ComplexFft(size);
      const real = Float64Array.from({ length: size }, () => random() - 0.5);
      const imaginary = Float64Array.from({ length: size }, () => random() - 0.5);
      const [expectedReal, expectedImaginary] = naiveDft(real, imaginary);
      fft.real.set(real);
      fft.imaginary.set(imaginary);
      fft.forward();
      for (let k = 0; k < size; k++) {
        expect(Math.abs(fft.real[k]! - expectedReal[k]!)).toBeLessThan(1e-11);
        expect(Math.abs(fft.imaginary[k]! - expectedImaginary[k]!)).toBeLessThan(1e-11);
      }
      fft.inverse();
      for (let n = 0; n < size; n++) {
        expect(Math.abs(fft.real[n]! / size - real[n]!)).toBeLessThan(1e-14);
        expect(Math.abs(fft.imaginary[n]! / size - imaginary[n]!)).toBeLessThan(1e-14);
      }
    },
  );

  it('gives the same transforms from input written in bit-reversed order, without the permutation', () => {
    const random = randomGenerator(21);
    const size = 128;
    const natural = new ComplexFft(size);
    const reversed = new ComplexFft(size);
    for (let n = 0; n < size; n++) {
      natural.real[n] = reversed.real[reversed.bitReversed[n]!] = random() - 0.5;
      natural.imaginary[n] = reversed.imaginary[reversed.bitReversed[n]!] = random() - 0.5;
    }
    natural.forward();
    reversed.forwardBitReversed();
    expect(Array.from(reversed.real)).toEqual(Array.from(natural.real));
    expect(Array.from(reversed.imaginary)).toEqual(Array.from(natural.imaginary));
    const spectrumReal = Float64Array.from(natural.real);
    const spectrumImaginary = Float64Array.from(natural.imaginary);
    for (let k = 0; k < size; k++) {
      reversed.real[reversed.bitReversed[k]!] = spectrumReal[k]!;
      reversed.imaginary[reversed.bitReversed[k]!] = spectrumImaginary[k]!;
    }
    natural.inverse();
    reversed.inverseBitReversed();
    expect(Array.from(reversed.real)).toEqual(Array.from(natural.real));
    expect(Array.from(reversed.imaginary)).toEqual(Array.from(natural.imaginary));
  });
});

describe('RealFft', () => {
  it('gives the power spectrum of a naive DFT of the zero-padded frame', () => {
    const random = randomGenerator(5);
    const frame = Float64Array.from({ length: 156 }, () => random() - 0.5);
    const power = new RealFft(256).powerSpectrum(frame);
    for (const k of [0, 1, 17, 64, 127, 128]) {
      let re = 0;
      let im = 0;
      frame.forEach((x, n) => {
        re += x * Math.cos((2 * Math.PI * k * n) / 256);
        im -= x * Math.sin((2 * Math.PI * k * n) / 256);
      });
      expect(Math.abs((power[k] ?? NaN) - (re * re + im * im))).toBeLessThan(1e-10 * (1 + re * re + im * im));
    }
  });

  it('refuses a size that is not a power of two', () => {
    expect(() => new RealFft(300)).toThrow(/power of two/);
  });
});

describe('autocorrelation and levinsonDurbin', () => {
  it('computes the biased autocorrelation by its definition', () => {
    const r = autocorrelation(Float64Array.of(1, 2, 3), 2);
    expect([...r]).toEqual([14, 8, 3]);
  });

  it('solves the normal equations: Σ_j a_j r[|i−j|] = −r[i] for i = 1..p', () => {
    const random = randomGenerator(11);
    const frame = Float64Array.from({ length: 400 }, () => random() - 0.5);
    const order = 10;
    const r = autocorrelation(frame, order);
    const { coefficients, errorPower } = levinsonDurbin(r, order);
    for (let i = 1; i <= order; i++) {
      let sum = 0;
      for (let j = 1; j <= order; j++) sum += (coefficients[j] ?? NaN) * (r[Math.abs(i - j)] ?? NaN);
      expect(sum + (r[i] ?? NaN)).toBeCloseTo(0, 10);
    }
    // E_p = r[0] + Σ a_j r[j]
    let predicted = r[0] ?? NaN;
    for (let j = 1; j <= order; j++) predicted += (coefficients[j] ?? NaN) * (r[j] ?? NaN);
    expect(errorPower).toBeCloseTo(predicted, 10);
  });

  it('recovers the coefficients of an AR(2) process', () => {
    // x[n] = 1.3 x[n−1] − 0.6 x[n−2] + e[n]  ⇒  A(z) = 1 − 1.3 z⁻¹ + 0.6 z⁻²
    const random = randomGenerator(3);
    const x = new Float64Array(200000);
    for (let n = 2; n < x.length; n++) x[n] = 1.3 * (x[n - 1] ?? 0) - 0.6 * (x[n - 2] ?? 0) + (random() - 0.5);
    const { coefficients } = levinsonDurbin(autocorrelation(x, 2), 2);
    expect(coefficients[1]).toBeCloseTo(-1.3, 2);
    expect(coefficients[2]).toBeCloseTo(0.6, 2);
  });

  it('gives A(z) = 1 for a silent frame, with the floor keeping it finite', () => {
    const { coefficients, errorPower } = levinsonDurbin(new Float64Array(11), 10, 1e-9);
    expect([...coefficients].map((value) => value + 0)).toEqual([1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]); // −0 is 0
    expect(errorPower).toBeCloseTo(1e-9, 20);
  });
});

describe('lpcToCepstrum', () => {
  it('gives c_n = a^n / n for the one-pole model 1 / (1 − a z⁻¹)', () => {
    const cepstra = lpcToCepstrum(Float64Array.of(1, -0.8), 6);
    cepstra.forEach((value, i) => expect(value).toBeCloseTo(0.8 ** (i + 1) / (i + 1), 14));
  });

  it('matches twice the real cepstrum of 1/|A(e^jω)| computed numerically', () => {
    const a = Float64Array.of(1, -1.3, 0.6, 0.1);
    const size = 4096;
    const cepstra = lpcToCepstrum(a, 8);
    for (let n = 1; n <= 8; n++) {
      // c_n = (1/π) ∫_0^π ln|1/A(e^jω)|·cos(nω) dω·... (twice the real cepstrum) by the rectangle rule
      let sum = 0;
      for (let k = 0; k < size; k++) {
        const omega = (2 * Math.PI * k) / size;
        let re = 0;
        let im = 0;
        a.forEach((coefficient, m) => {
          re += coefficient * Math.cos(omega * m);
          im -= coefficient * Math.sin(omega * m);
        });
        sum += -0.5 * Math.log(re * re + im * im) * Math.cos(n * omega);
      }
      expect(cepstra[n - 1]).toBeCloseTo((2 * sum) / size, 8);
    }
  });
});
