// The push (TTS) source on the chunks a synthesiser may send, with a stand-in AudioContext (scheduling only): huge
// chunks are analysed in bounded blocks with the frames of small ones, empty chunks and rate changes are handled,
// bad chunks throw a typed error, and every frame is finite.
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it, vi } from 'vitest';
import { DEFAULT_SPEECH_ACTIVITY } from '../../../src/audio/speechActivity.ts';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { ANALYSIS_BLOCK_SAMPLES } from '../../../src/inference/analyzeAudio.ts';
import type { ModelFrame } from '../../../src/inference/fapStream.ts';
import { loadModel, type LoadedModel } from '../../../src/inference/loadModel.ts';
import type { FrameSink } from '../../../src/sources/frameSink.ts';
import { openPushSource, pushSource, type PushSource } from '../../../src/sources/pushSource.ts';

vi.setConfig({ testTimeout: 60_000 });

let model: LoadedModel;
beforeAll(async () => {
  const sidecar = new URL('../../fixtures/models/random-default.json', import.meta.url);
  model = await loadModel({
    sidecar: JSON.parse(readFileSync(sidecar, 'utf8')),
    onnx: new Uint8Array(readFileSync(new URL('random-default.onnx', sidecar))),
  });
});
afterAll(() => model.dispose());

/** The parts of an AudioContext the push source uses; time stands still at 0, so nothing underruns. */
function stubContext() {
  const starts: { when: number; length: number; rateHz: number }[] = [];
  const context = {
    currentTime: 0,
    destination: {},
    createBuffer: (_channels: number, length: number, rateHz: number) => {
      const data = new Float32Array(length);
      return { length, sampleRate: rateHz, getChannelData: () => data };
    },
    createBufferSource() {
      const node = {
        buffer: undefined as undefined | { length: number; sampleRate: number },
        onended: null,
        connect: () => undefined,
        disconnect: () => undefined,
        stop: () => undefined,
        start: (when: number) => starts.push({ when, length: node.buffer!.length, rateHz: node.buffer!.sampleRate }),
      };
      return node;
    },
  };
  return { context: context as unknown as AudioContext, starts };
}

async function connected(runModel: LoadedModel = model) {
  const frames: ModelFrame[] = [];
  const errors: unknown[] = [];
  const sink: FrameSink = {
    addFrames: (ready) => frames.push(...ready),
    addSpeechEvents: () => undefined,
    truncateFrom: () => undefined,
    reportTiming: () => undefined,
    reportError: (error) => errors.push(error),
    sourceEnded: () => undefined,
  };
  const { context, starts } = stubContext();
  const source: PushSource = pushSource();
  await openPushSource(source, {
    context,
    model: runModel,
    mainThreadModel: () => Promise.resolve(runModel),
    workletUrl: '',
    loadTimeoutSeconds: 1,
    sink,
    speech: DEFAULT_SPEECH_ACTIVITY,
  });
  return { source, frames, errors, starts };
}

const voice = (length: number, rateHz: number): Float32Array =>
  Float32Array.from(
    { length },
    (_, i) => 0.5 * Math.sin((2 * Math.PI * 170 * i) / rateHz) * Math.abs(Math.sin(i / 3000)),
  );

function expectFinite(frames: readonly ModelFrame[]): void {
  for (const frame of frames)
    for (const fap of model.sidecar.output.faps) expect(Number.isFinite(frame.values[fap]!)).toBe(true);
}

describe('pushSource chunks', () => {
  it('analyses one huge chunk in bounded blocks, giving the frames of the same audio in small chunks', async () => {
    const samples = voice(16000 * 12, 16000); // 12 s in one append: 3 analysis blocks
    const batches: number[] = [];
    const counting: LoadedModel = { ...model, run: (w, batch) => (batches.push(batch), model.run(w, batch)) };
    const huge = await connected(counting);
    await huge.source.append(samples, 16000);
    await huge.source.flush();
    const small = await connected();
    for (let start = 0; start < samples.length; start += 8000)
      await small.source.append(samples.subarray(start, start + 8000), 16000);
    await small.source.flush();
    expect(huge.errors).toEqual([]);
    expect(huge.frames.length).toBe(12 * 25);
    expect(huge.frames.length).toBe(small.frames.length);
    huge.frames.forEach((frame, n) => {
      expect(frame.time).toBeCloseTo(small.frames[n]!.time, 9);
      for (const fap of model.sidecar.output.faps)
        expect(Math.abs(frame.values[fap]! - small.frames[n]!.values[fap]!)).toBeLessThanOrEqual(1e-3);
    });
    const framesPerBlock = Math.ceil((ANALYSIS_BLOCK_SAMPLES / 16000) * 25) + 1;
    expect(Math.max(...batches)).toBeLessThanOrEqual(framesPerBlock);
    expect(huge.starts).toEqual([{ when: huge.starts[0]!.when, length: samples.length, rateHz: 16000 }]);
  });

  it('analyses what was appended even if the caller reuses its buffer before the analysis ran', async () => {
    const samples = voice(16000 * 6, 16000);
    const reference = await connected();
    await reference.source.append(samples.slice(), 16000);
    await reference.source.flush();
    const reused = await connected();
    const buffer = samples.slice();
    const appended = reused.source.append(buffer, 16000);
    buffer.fill(0); // the TTS engine refills its buffer at once
    await appended;
    await reused.source.flush();
    expect(reused.frames.map((frame) => frame.values[3])).toEqual(reference.frames.map((frame) => frame.values[3]));
  });

  it('takes zero-length chunks anywhere, and a rate change starts a new utterance after the last one', async () => {
    const { source, frames, errors, starts } = await connected();
    await source.append(new Float32Array(0), 16000);
    await source.append(voice(16000, 16000), 16000); // 1 s at 16 kHz
    await source.append(new Float32Array(0), 16000);
    await source.append(voice(44100, 44100), 44100); // 1 s at 44.1 kHz: a new utterance
    await source.append(voice(24000, 48000), 48000); // 0.5 s at 48 kHz: another
    await source.flush();
    expect(errors).toEqual([]);
    expect(starts.map((start) => start.rateHz)).toEqual([16000, 44100, 48000]);
    // Back to back on the context clock, and 25 + 25 + 13 frames, each stamped within its utterance.
    expect(starts[1]!.when).toBeCloseTo(starts[0]!.when + 1, 9);
    expect(starts[2]!.when).toBeCloseTo(starts[1]!.when + 1, 9);
    expect(frames.length).toBe(25 + 25 + 13);
    expect(frames[25]!.time).toBeCloseTo(starts[1]!.when, 9);
    expect(frames[50]!.time).toBeCloseTo(starts[2]!.when, 9);
    expectFinite(frames);
  });

  it('throws a typed error for a bad chunk and keeps working after it', async () => {
    const { source, frames, errors } = await connected();
    const nan = voice(1600, 16000);
    nan[77] = NaN;
    const bad: [Float32Array, number, RegExp][] = [
      [nan, 16000, /the pushed chunk: sample 77 is NaN/],
      [Float32Array.of(0, 2), 16000, /sample 1 is 2/],
      [voice(100, 16000), 4000, /4000 Hz/],
      [voice(100, 16000), 22050.5, /22050\.5 Hz/],
      [new Int16Array(100) as unknown as Float32Array, 16000, /Float32Array/],
    ];
    for (const [samples, rateHz, message] of bad) {
      let caught: unknown;
      try {
        await source.append(samples, rateHz);
      } catch (error) {
        caught = error;
      }
      expect(isSpeechFaceError(caught)).toBe(true);
      expect((caught as Error).message).toMatch(message);
    }
    await source.append(voice(16000, 16000), 16000);
    await source.flush();
    expect(errors).toEqual([]);
    expect(frames.length).toBe(25);
    expectFinite(frames);
  });
});
