import { describe, expect, it } from 'vitest';
import {
  ANTI_ALIASED_RESAMPLER_SPEC,
  DEFAULT_RESAMPLER_SPEC,
  resample,
  type ResamplerSpec,
  SCIPY_RESAMPLE_POLY_SPEC,
  StreamingResampler,
} from '../../../src/audio/index.ts';
import { SpeechFaceError } from '../../../src/errors.ts';
import { randomChunkSizes, whiteNoise } from '../features/testSignals.ts';
import { passbandReport, sine, stopbandReport } from './resampleMeasure.ts';

/** Push `input` through a fresh resampler in random chunk sizes (0 to maxChunk samples), then flush. */
function resampleInChunks(
  input: Float32Array,
  fromHz: number,
  toHz: number,
  spec: ResamplerSpec,
  seed: number,
  maxChunk: number,
) {
  const resampler = new StreamingResampler(fromHz, toHz, spec);
  const pieces: number[] = [];
  let position = 0;
  for (const size of randomChunkSizes(input.length, seed, maxChunk)) {
    const chunk = input.subarray(position, position + size);
    position += size;
    const output = new Float32Array(resampler.maxOutputLength(chunk.length));
    const written = resampler.process(chunk, output);
    pieces.push(...output.subarray(0, written));
  }
  const tail = new Float32Array(resampler.maxFlushLength());
  pieces.push(...tail.subarray(0, resampler.flush(tail)));
  return Float32Array.from(pieces);
}

// Rate pairs: the common AudioContext rates to both model rates, upsampling, a ratio with more than 512
// distinct phases (the interpolated table), and the identity.
const RATE_PAIRS: [number, number][] = [
  [48000, 16000],
  [44100, 16000],
  [48000, 8040],
  [44100, 8040],
  [96000, 8040],
  [8000, 16000],
  [8000, 8040],
  [44101, 16000],
  [16000, 16000],
];

const SPECS = [
  ['anti-aliased', ANTI_ALIASED_RESAMPLER_SPEC],
  ['scipy-compatible', SCIPY_RESAMPLE_POLY_SPEC],
] as const;

describe('StreamingResampler', () => {
  it('defaults to the training side resampler (scipy resample_poly)', () => {
    expect(DEFAULT_RESAMPLER_SPEC).toBe(SCIPY_RESAMPLE_POLY_SPEC);
  });

  describe.each(SPECS)('%s spec', (_, spec) => {
    it.each(RATE_PAIRS)('gives the same samples for any chunking, %i Hz to %i Hz', (fromHz, toHz) => {
      const input = whiteNoise(9000, fromHz + toHz);
      const oneShot = resample(input, fromHz, toHz, spec);
      expect(oneShot.length).toBe(Math.ceil((input.length * toHz) / fromHz));
      for (const [seed, maxChunk] of [
        [1, 3],
        [2, 128],
        [3, 5000],
      ] as const) {
        const chunked = resampleInChunks(input, fromHz, toHz, spec, seed, maxChunk);
        expect(chunked.length).toBe(oneShot.length);
        // The same arithmetic in the same order: equal to float32 rounding, in practice bit for bit.
        for (let i = 0; i < oneShot.length; i++) {
          expect(Math.abs((chunked[i] ?? NaN) - (oneShot[i] ?? NaN))).toBeLessThan(1e-7);
        }
      }
    });
  });

  describe('anti-aliased spec', () => {
    it.each(RATE_PAIRS.filter(([fromHz, toHz]) => fromHz !== toHz))(
      'is flat within ±0.1 dB up to 0.95 × the lower Nyquist frequency, with aliases and images ≥ 60 dB down, %i Hz to %i Hz',
      (fromHz, toHz) => {
        const { rippleDb, residualDb } = passbandReport(fromHz, toHz, 0.95, ANTI_ALIASED_RESAMPLER_SPEC);
        expect(rippleDb).toBeLessThan(0.1);
        expect(residualDb).toBeLessThan(-60);
      },
    );

    it.each(RATE_PAIRS.filter(([fromHz, toHz]) => fromHz > toHz))(
      'rejects everything from the output Nyquist frequency up by at least 60 dB, %i Hz to %i Hz',
      (fromHz, toHz) => {
        expect(stopbandReport(fromHz, toHz, 1, ANTI_ALIASED_RESAMPLER_SPEC)).toBeLessThan(-60);
      },
    );
  });

  describe('scipy-compatible spec (its measured response, so a change to it shows)', () => {
    it.each([
      [44100, 16000],
      [48000, 8040],
    ])(
      'is flat within ±0.1 dB to 0.75 × and 60 dB down from 1.5 × the output Nyquist frequency, %i Hz to %i Hz',
      (fromHz, toHz) => {
        expect(passbandReport(fromHz, toHz, 0.75, SCIPY_RESAMPLE_POLY_SPEC).rippleDb).toBeLessThan(0.1);
        expect(stopbandReport(fromHz, toHz, 1.5, SCIPY_RESAMPLE_POLY_SPEC)).toBeLessThan(-60);
      },
    );
  });

  it('keeps a constant signal constant (DC gain exactly 1)', () => {
    const output = resample(new Float32Array(4800).fill(0.25), 48000, 8040, ANTI_ALIASED_RESAMPLER_SPEC);
    // Away from the zero padding at both ends (the filter is at most 0.02 s long each side).
    for (let i = 200; i < output.length - 200; i++) expect(Math.abs((output[i] ?? NaN) - 0.25)).toBeLessThan(1e-6);
  });

  it('is time-aligned: an impulse at input sample k peaks at output time k / fromHz', () => {
    const input = new Float32Array(4410);
    input[2205] = 1; // 50 ms at 44.1 kHz
    const output = resample(input, 44100, 16000);
    let peak = 0;
    for (let i = 1; i < output.length; i++) if ((output[i] ?? 0) > (output[peak] ?? 0)) peak = i;
    expect(peak).toBe(800); // 50 ms at 16 kHz
  });

  it('emits an output sample once the input reaches halfTaps samples past its instant (the stated latency)', () => {
    const resampler = new StreamingResampler(48000, 16000, ANTI_ALIASED_RESAMPLER_SPEC);
    const { halfTaps } = resampler.filter;
    expect(resampler.latencySeconds).toBeCloseTo(halfTaps / 48000, 12);
    expect(resampler.latencySeconds).toBeLessThan(0.01);
    // scipy's filter is 10 output samples long each side: 30 input samples at 3:1.
    expect(new StreamingResampler(48000, 16000, SCIPY_RESAMPLE_POLY_SPEC).latencySeconds).toBeCloseTo(30 / 48000, 12);
    const output = new Float32Array(resampler.maxOutputLength(1000));
    // Output n sits at input sample 3n and needs samples up to 3n + halfTaps.
    expect(resampler.process(new Float32Array(1000), output)).toBe(Math.floor((1000 - 1 - halfTaps) / 3) + 1);
  });

  it('keeps a sine at its level and phase across rates', () => {
    const output = resample(sine(1000, 44100, 0.2), 44100, 8040, ANTI_ALIASED_RESAMPLER_SPEC);
    const expected = sine(1000, 8040, 0.2);
    for (let n = 400; n < 1200; n++) expect(Math.abs((output[n] ?? NaN) - (expected[n] ?? NaN))).toBeLessThan(1e-4);
  });

  it('rejects rates outside 8-96 kHz or not whole Hz with a typed error', () => {
    expect(() => new StreamingResampler(7000, 16000)).toThrow(SpeechFaceError);
    expect(() => new StreamingResampler(7000, 16000)).toThrow(/^UNSUPPORTED_SAMPLE_RATE: /);
    expect(() => new StreamingResampler(192000, 16000)).toThrow(/8000 to 96000 Hz/);
    expect(() => new StreamingResampler(44100.5, 16000)).toThrow(/integer rate/);
  });

  it('refuses an output buffer too small, and use after flush, naming the fix', () => {
    const resampler = new StreamingResampler(48000, 16000);
    expect(() => resampler.process(new Float32Array(300), new Float32Array(10))).toThrow(/maxOutputLength/);
    resampler.flush(new Float32Array(resampler.maxFlushLength()));
    expect(() => resampler.process(new Float32Array(3), new Float32Array(10))).toThrow(/reset\(\)/);
    resampler.reset();
    expect(resampler.process(new Float32Array(3), new Float32Array(10))).toBe(0);
  });
});
