// analyzeAudio on the inputs a user can hand it: odd signals give finite frames, bad ones a typed error naming the
// sample or the rate, and a long signal is analysed in bounded blocks (equal to any other blocking).
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it, vi } from 'vitest';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { DEFAULT_LIP_CLEARANCE } from '../../../src/fap/faceDriver.ts';
import { constrainFaps, FAP_LIMITS } from '../../../src/fap/fapLimits.ts';
import { ANALYSIS_BLOCK_SAMPLES, analyzeAudio, analyzeBlocks } from '../../../src/inference/analyzeAudio.ts';
import { outputFrameCount } from '../../../src/inference/index.ts';
import { loadModel, type LoadedModel } from '../../../src/inference/loadModel.ts';
import type { ModelFrame } from '../../../src/inference/fapStream.ts';

vi.setConfig({ testTimeout: 60_000 });

const MODEL = new URL('../../fixtures/models/random-default.json', import.meta.url);
let model: LoadedModel;

beforeAll(async () => {
  model = await loadModel({
    sidecar: JSON.parse(readFileSync(MODEL, 'utf8')),
    onnx: new Uint8Array(readFileSync(new URL('random-default.onnx', MODEL))),
  });
});
afterAll(() => model.dispose());

/** A reproducible uniform noise in [−amplitude, amplitude], `[length]`. */
function noise(length: number, amplitude: number, seed = 1): Float32Array {
  let state = seed;
  return Float32Array.from({ length }, () => {
    state = (state * 1103515245 + 12345) % 2 ** 31;
    return amplitude * (2 * (state / 2 ** 31) - 1);
  });
}

const speechLike = (length: number, rateHz: number): Float32Array =>
  Float32Array.from(
    { length },
    (_, i) => (0.6 * Math.sin((2 * Math.PI * 220 * i) / rateHz) * (1 + Math.sin(i / 900))) / 2,
  );

/** Every FAP the model drives is finite, and what a face applies after `constrainFaps` is within FAP_LIMITS. */
function expectFiniteFrames(frames: readonly ModelFrame[]): void {
  for (const frame of frames) {
    expect(Number.isFinite(frame.time)).toBe(true);
    for (const fap of model.sidecar.output.faps) expect(Number.isFinite(frame.values[fap]!)).toBe(true);
    const applied = constrainFaps(Float32Array.from(frame.values), DEFAULT_LIP_CLEARANCE);
    for (const fap of model.sidecar.output.faps) {
      const [low, high] = FAP_LIMITS[fap]!;
      expect(applied[fap]!).toBeGreaterThanOrEqual(low);
      expect(applied[fap]!).toBeLessThanOrEqual(high);
    }
  }
}

function expectSameFrames(actual: readonly ModelFrame[], expected: readonly ModelFrame[], tolerance: number): void {
  expect(actual.length).toBe(expected.length);
  actual.forEach((frame, n) => {
    expect(frame.time).toBeCloseTo(expected[n]!.time, 9);
    for (const fap of model.sidecar.output.faps)
      expect(Math.abs(frame.values[fap]! - expected[n]!.values[fap]!)).toBeLessThanOrEqual(tolerance);
  });
}

async function rejection(run: () => Promise<unknown>): Promise<unknown> {
  try {
    await run();
  } catch (error) {
    return error;
  }
  throw new Error('expected a rejection');
}

describe('analyzeAudio on odd but valid signals', () => {
  const rateHz = 16000;
  const length = 24_000; // 1.5 s
  const cases: [string, Float32Array][] = [
    ['digital silence', new Float32Array(length)],
    ['denormal samples (1e-40)', new Float32Array(length).fill(1e-40)],
    ['near-silence (−140 dBFS noise)', noise(length, 1e-7)],
    ['a DC offset of 0.9', new Float32Array(length).fill(0.9)],
    ['a hard-clipped square wave at ±1', Float32Array.from({ length }, (_, i) => (Math.floor(i / 40) % 2 ? 1 : -1))],
    ['full-scale noise (extreme loudness)', noise(length, 1)],
    ['a hair over full scale (1.0009)', new Float32Array(length).fill(1.0009)],
  ];
  for (const [name, samples] of cases) {
    it(`gives one finite frame per 40 ms for ${name}`, async () => {
      const frames = await analyzeAudio(model, samples, rateHz);
      expect(frames.length).toBe(outputFrameCount(samples.length, model.timing));
      expect(frames.length).toBeGreaterThan(0);
      expectFiniteFrames(frames);
    });
  }

  it('gives no frames for no samples, or for fewer than one feature window', async () => {
    expect(await analyzeAudio(model, new Float32Array(0), rateHz)).toEqual([]);
    expect(outputFrameCount(1, model.timing)).toBe(0); // the Python reference's count too
    expect(await analyzeAudio(model, Float32Array.of(0.5), rateHz)).toEqual([]);
  });

  for (const inputRateHz of [8000, 11025, 22050, 44100, 48000, 96000]) {
    it(`analyses ${inputRateHz} Hz input: the frame count of its duration, finite`, async () => {
      const seconds = 1.2;
      const samples = speechLike(Math.round(seconds * inputRateHz), inputRateHz);
      const frames = await analyzeAudio(model, samples, inputRateHz);
      expect(frames.length).toBe(Math.ceil(seconds * model.sidecar.output.frameRateHz - 1e-9));
      expectFiniteFrames(frames);
    });
  }
});

describe('analyzeAudio refuses bad input with a typed error', () => {
  const good = speechLike(8000, 16000);
  const withValue = (index: number, value: number): Float32Array => {
    const samples = good.slice();
    samples[index] = value;
    return samples;
  };
  const cases: [string, () => Promise<unknown>, RegExp][] = [
    ['a NaN sample, naming its index', () => analyzeAudio(model, withValue(4321, NaN), 16000), /sample 4321 is NaN/],
    ['an infinite sample', () => analyzeAudio(model, withValue(7, Infinity), 16000), /sample 7 is Infinity/],
    ['a sample beyond full scale', () => analyzeAudio(model, withValue(9, -1.5), 16000), /sample 9 is -1\.5/],
    ['integer PCM not scaled', () => analyzeAudio(model, withValue(0, 12000), 16000), /sample 0 is 12000/],
    ['a rate below 8 kHz', () => analyzeAudio(model, good, 7999), /7999 Hz/],
    ['a rate above 96 kHz', () => analyzeAudio(model, good, 192000), /192000 Hz/],
    ['a fractional rate', () => analyzeAudio(model, good, 44100.5), /44100\.5 Hz/],
    ['a NaN rate', () => analyzeAudio(model, good, NaN), /NaN Hz/],
    [
      'a Float64Array',
      () => analyzeAudio(model, new Float64Array(100) as unknown as Float32Array, 16000),
      /Float32Array/,
    ],
    ['a plain array', () => analyzeAudio(model, [0, 0.1] as unknown as Float32Array, 16000), /Float32Array/],
  ];
  for (const [name, run, message] of cases) {
    it(`refuses ${name}`, async () => {
      const error = await rejection(run);
      expect(isSpeechFaceError(error)).toBe(true);
      expect((error as Error).message).toMatch(message);
      expect((error as Error).message).toMatch(/Fix: /);
    });
  }

  it('refuses a model that answers NaN with INFERENCE_FAILED naming the frame, instead of showing it', async () => {
    const broken: LoadedModel = {
      ...model,
      run: async (windows, batch) => {
        const outputs = await model.run(windows, batch);
        if (batch > 3) outputs[3 * model.decoder.outputDimension + 1] = NaN;
        return outputs;
      },
    };
    const error = await rejection(() => analyzeAudio(broken, good, 16000));
    expect(isSpeechFaceError(error, 'INFERENCE_FAILED')).toBe(true);
    expect((error as Error).message).toMatch(/the model gave NaN for output 1 of frame 3/);
  });

  it('names the index in the whole signal of a bad sample in a later block', async () => {
    const blocks = [good, withValue(100, NaN)];
    const error = await rejection(async () => {
      for await (const frames of analyzeBlocks(model, blocks, 16000, { label: 'speech.wav' })) void frames;
    });
    expect((error as Error).message).toMatch(/speech\.wav: sample 8100 is NaN/);
  });
});

describe('analysis in bounded blocks', () => {
  it('equals the whole-signal result whatever the blocking, with or without resampling', async () => {
    for (const rateHz of [16000, 44100]) {
      const samples = speechLike(Math.round(3.1 * rateHz), rateHz);
      const whole = await analyzeAudio(model, samples, rateHz, { blockSamples: samples.length });
      const small = await analyzeAudio(model, samples, rateHz, { blockSamples: 997 });
      expectSameFrames(small, whole, 1e-4);
      // Blocks handed in at odd sizes, then split again inside.
      const handed: ModelFrame[] = [];
      const pieces = [samples.subarray(0, 1), samples.subarray(1, 5000), samples.subarray(5000)];
      for await (const frames of analyzeBlocks(model, pieces, rateHz, { blockSamples: 4096 })) handed.push(...frames);
      expectSameFrames(handed, whole, 1e-4);
    }
  });

  it('never runs the model on more windows than one block gives, however long the signal', async () => {
    const batches: number[] = [];
    const counting: LoadedModel = {
      ...model,
      run: (windows, batch) => {
        batches.push(batch);
        return model.run(windows, batch);
      },
    };
    const rateHz = model.timing.sampleRateHz;
    const samples = speechLike(Math.round(30 * rateHz), rateHz); // 30 s, 7 blocks
    const frames = await analyzeAudio(counting, samples, rateHz);
    expect(frames.length).toBe(outputFrameCount(samples.length, model.timing));
    const framesPerBlock = Math.ceil((ANALYSIS_BLOCK_SAMPLES / rateHz) * model.sidecar.output.frameRateHz) + 1;
    expect(batches.length).toBeGreaterThan(5);
    expect(Math.max(...batches)).toBeLessThanOrEqual(framesPerBlock);
  });
});
