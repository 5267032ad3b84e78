// SpeechFace's lifecycle and its faults, in Node with the random-weight default-preset model: connect waiting for a
// suspended context, listeners that throw, disconnect, dispose, an aborted create. (Apart from speechface.test.ts:
// its 404 test leaves onnxruntime-web's wasm backend failed for the rest of that file's process.)
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { isSpeechFaceError } from '../../src/errors.ts';
import { SpeechFace, pushSource } from '../../src/index.ts';
import { decodeWav } from '../../src/audio/wavFile.ts';
import { clampToFapLimits, FAP_LIMITS } from '../../src/fap/fapLimits.ts';
import { analyzeRawAudio } from '../../src/inference/analyzeAudio.ts';
import type { ModelFrame } from '../../src/inference/fapStream.ts';
import type { LoadedModel, ModelInfo } from '../../src/inference/loadModel.ts';

/** A SpeechFace's model as `create()` loaded it here: on the main thread (Node has no Worker), the whole LoadedModel. */
const mainThreadModel = (model: ModelInfo): LoadedModel => model as LoadedModel;

async function rejection(promise: Promise<unknown>): Promise<unknown> {
  return promise.then(
    () => undefined,
    (error: unknown) => error,
  );
}

/**
 * Just enough of an AudioContext for SpeechFace in Node: a state machine with 'statechange' events, a clock the test
 * sets, and buffer nodes that record what they were asked to play. The thing under test is SpeechFace, not this.
 */
class TestAudioContext extends EventTarget {
  state: AudioContextState = 'running';
  currentTime = 0;
  readonly sampleRate = 48000;
  readonly outputLatency = 0;
  readonly baseLatency = 0;
  readonly destination = {};
  closed = 0;
  /** Seconds after resume() until the state turns 'running' (a slow device), or undefined: it never does. */
  resumeDelaySeconds: number | undefined = 0;
  static created = 0;

  constructor() {
    super();
    TestAudioContext.created += 1;
  }

  resume(): Promise<void> {
    const delay = this.resumeDelaySeconds;
    if (delay !== undefined) setTimeout(() => this.setState('running'), delay * 1000);
    return Promise.resolve(); // resolves at once, as Chromium does for a context that is still starting
  }

  async close(): Promise<void> {
    this.closed += 1;
    this.setState('closed');
  }

  setState(state: AudioContextState): void {
    if (this.state === state) return;
    this.state = state;
    this.dispatchEvent(new Event('statechange'));
  }

  createGain(): unknown {
    return { gain: { value: 1 }, connect: () => undefined, disconnect: () => undefined };
  }

  createBuffer(_channels: number, length: number): unknown {
    const data = new Float32Array(length);
    return { getChannelData: () => data };
  }

  createBufferSource(): unknown {
    return {
      buffer: null,
      onended: null,
      connect: () => undefined,
      disconnect: () => undefined,
      start: () => {},
      stop: () => {},
    };
  }
}

const randomDefault = {
  sidecar: readFileSync(new URL('../fixtures/models/random-default.json', import.meta.url), 'utf8'),
  onnx: readFileSync(new URL('../fixtures/models/random-default.onnx', import.meta.url)),
};

function tone(seconds: number, rateHz: number): Float32Array {
  const samples = new Float32Array(Math.round(seconds * rateHz));
  for (let i = 0; i < samples.length; i += 1) samples[i] = 0.4 * Math.sin((2 * Math.PI * 180 * i) / rateHz);
  return samples;
}

async function createWith(context: TestAudioContext, options: Record<string, unknown> = {}): Promise<SpeechFace> {
  return SpeechFace.create({ model: randomDefault, audioContext: context as unknown as AudioContext, ...options });
}

/** A SpeechFace on `context` speaking 1 s of tone pushed in whole; the clock set to 0.6 s, inside the tone. */
async function speakingTone(context: TestAudioContext): Promise<SpeechFace> {
  const speech = await createWith(context);
  const source = pushSource();
  await speech.connect(source);
  await source.append(tone(1, 16000), 16000);
  await source.flush();
  context.currentTime = 0.6;
  return speech;
}

describe('SpeechFace lifecycle and faults', () => {
  it("connect() waits for the context's real state change, longer than the 300 ms it once gave up after", async () => {
    const context = new TestAudioContext();
    const speech = await createWith(context, { resumeTimeoutSeconds: 5 });
    context.setState('suspended');
    context.resumeDelaySeconds = 0.5;
    await speech.connect(pushSource());
    expect(speech.state).toBe('running');
    await speech.dispose();
  });

  it('connect() fails with AUDIO_CONTEXT_SUSPENDED after resumeTimeoutSeconds when the context never runs', async () => {
    const context = new TestAudioContext();
    const speech = await createWith(context, { resumeTimeoutSeconds: 0.2 });
    context.setState('suspended');
    context.resumeDelaySeconds = undefined;
    const error = await rejection(speech.connect(pushSource()));
    expect(isSpeechFaceError(error, 'AUDIO_CONTEXT_SUSPENDED')).toBe(true);
    expect(String(error)).toContain('stayed "suspended" for 0.2 s after resume()');
    expect(speech.state).toBe('idle');
    await speech.dispose();
  });

  it('refuses a resume timeout that is not seconds > 0', async () => {
    const error = await rejection(createWith(new TestAudioContext(), { resumeTimeoutSeconds: 0 }));
    expect(String(error)).toMatch(/INVALID_OPTIONS: options.resumeTimeoutSeconds must be seconds > 0/);
  });

  it('a listener that throws does not break update(): the others run and an error event says what failed', async () => {
    const context = new TestAudioContext();
    const speech = await createWith(context);
    const heard: string[] = [];
    const errors: unknown[] = [];
    speech.on('speechstart', () => {
      throw new Error('host bug');
    });
    speech.on('speechstart', () => heard.push('speechstart'));
    speech.on('error', (error) => errors.push(error));
    const source = pushSource();
    await speech.connect(source);
    await source.append(tone(1, 16000), 16000);
    context.currentTime = 0.8; // the tone started playing 0.1 s after the first append
    const frame = speech.update(1 / 60);
    expect(frame.values.every(Number.isFinite)).toBe(true);
    expect(heard).toEqual(['speechstart']);
    expect(errors).toHaveLength(1);
    expect(isSpeechFaceError(errors[0], 'LISTENER_FAILED')).toBe(true);
    expect(String(errors[0])).toContain("a 'speechstart' listener threw Error: host bug");
    expect(() => speech.update(1 / 60)).not.toThrow();
    await speech.dispose();
  });

  it('disconnect() puts the reused output frame back at rest at once (exact zeros, not a decaying tail)', async () => {
    const context = new TestAudioContext();
    const speech = await speakingTone(context);
    const speaking = speech.update(1 / 60);
    expect(speaking.values.some((value) => value !== 0)).toBe(true);
    await speech.disconnect();
    expect(speech.update(1 / 60).values.every((value) => value === 0)).toBe(true);
    await speech.dispose();
  });

  it('update() holds its instant over a few ms of clock jitter, and takes a step back of more than 0.1 s', async () => {
    const context = new TestAudioContext();
    const speech = await speakingTone(context);
    const shownFirst = speech.update(1 / 60).time;
    const valuesFirst = [...speech.update(0).values];
    context.currentTime = 0.597; // a late output timestamp under load steps the clock back 3 ms
    const held = speech.update(1 / 60);
    expect(held.time).toBe(shownFirst);
    expect([...held.values]).toEqual(valuesFirst); // the same instant, not easing to rest: the context runs
    context.currentTime = 0.4;
    expect(speech.update(1 / 60).time).toBeCloseTo(0.4, 9);
    await speech.dispose();
  });

  it("'frame' events and update() stay within FAP_LIMITS: the events are clampToFapLimits of the raw frames", async () => {
    // random-paper on a hard-clipped GRID clip: its raw frames go past the limits (tests/unit/inference/clampedFrames).
    const paper = {
      sidecar: readFileSync(new URL('../fixtures/models/random-paper.json', import.meta.url), 'utf8'),
      onnx: readFileSync(new URL('../fixtures/models/random-paper.onnx', import.meta.url)),
    };
    const grid = decodeWav(readFileSync(new URL('../fixtures/audio/grid-s1-bbaf3s.wav', import.meta.url)));
    const samples = grid.samples.map((value) => Math.max(-1, Math.min(1, 4 * value)));
    const context = new TestAudioContext();
    const speech = await createWith(context, { model: paper });
    const faps = speech.model.sidecar.output.faps;
    const raw = await analyzeRawAudio(mainThreadModel(speech.model), samples, grid.sampleRateHz);
    const outside = (values: Float32Array): number =>
      faps.filter((fap) => !(values[fap]! >= FAP_LIMITS[fap]![0] && values[fap]! <= FAP_LIMITS[fap]![1])).length;
    expect(raw.reduce((count, frame) => count + outside(frame.values), 0)).toBeGreaterThan(0);
    const events: ModelFrame[] = [];
    speech.on('frame', (frame) => events.push(frame));
    const source = pushSource();
    await speech.connect(source);
    await source.append(samples, grid.sampleRateHz);
    await source.flush();
    for (let step = 0; step * (1 / 60) < samples.length / grid.sampleRateHz + 0.5; step += 1) {
      context.currentTime = step / 60;
      expect(outside(speech.update(1 / 60).values)).toBe(0);
    }
    expect(events.length).toBe(raw.length);
    for (const event of events) {
      const expected = clampToFapLimits(Float32Array.from(raw[event.index]!.values));
      expect(outside(event.values)).toBe(0);
      // The push source resamples in its own blocks: equal to float32 rounding.
      for (const fap of faps) expect(Math.abs(event.values[fap]! - expected[fap]!)).toBeLessThanOrEqual(1e-3);
    }
    await speech.dispose();
  });

  it('analyses a push source with the playback model of { live, playback }, and model follows the source', async () => {
    // Two models with other FAPs and rates (random-default 36 FAPs at 25 Hz, random-paper 44 at 15 Hz): the push
    // source's frames are the playback model's, on its own timeline.
    const paper = {
      sidecar: readFileSync(new URL('../fixtures/models/random-paper.json', import.meta.url), 'utf8'),
      onnx: readFileSync(new URL('../fixtures/models/random-paper.onnx', import.meta.url)),
    };
    const context = new TestAudioContext();
    const speech = await createWith(context, { model: { live: randomDefault, playback: paper } });
    expect(speech.models.live).not.toBe(speech.models.playback);
    expect(speech.model).toBe(speech.models.live);
    const samples = tone(1, 16000);
    const expected = await analyzeRawAudio(mainThreadModel(speech.models.playback), samples, 16000);
    const events: ModelFrame[] = [];
    speech.on('frame', (frame) => events.push(frame));
    const source = pushSource();
    await speech.connect(source);
    expect(speech.model).toBe(speech.models.playback);
    await source.append(samples, 16000);
    await source.flush();
    for (let step = 0; step * (1 / 60) < 1.5; step += 1) {
      context.currentTime = step / 60;
      speech.update(1 / 60);
    }
    expect(events.length).toBe(expected.length);
    const faps = speech.models.playback.sidecar.output.faps;
    for (const event of events) {
      const raw = clampToFapLimits(Float32Array.from(expected[event.index]!.values));
      for (const fap of faps) expect(Math.abs(event.values[fap]! - raw[fap]!)).toBeLessThanOrEqual(1e-3);
    }
    await speech.dispose();
  }, 30_000); // the first onnxruntime-web session of the file when run alone: seconds on a loaded machine

  it('loads a model named for both kinds once', async () => {
    const same = await createWith(new TestAudioContext(), { model: { live: randomDefault, playback: randomDefault } });
    expect(same.models.live).toBe(same.models.playback);
    await same.dispose();
  });

  it('fails create() with MODEL_LOAD_FAILED naming the playback model when only that one is broken', async () => {
    const broken = { sidecar: randomDefault.sidecar, onnx: new Uint8Array([1, 2, 3]), label: 'broken-playback' };
    const error = await rejection(
      createWith(new TestAudioContext(), { model: { playback: broken, live: randomDefault } }),
    );
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain('broken-playback');
  });

  it('dispose() goes straight to disposed (never through loading), once, and closes a context it created', async () => {
    const original = (globalThis as { AudioContext?: unknown }).AudioContext;
    (globalThis as { AudioContext?: unknown }).AudioContext = TestAudioContext;
    try {
      const speech = await SpeechFace.create({ model: randomDefault });
      const states: string[] = [];
      speech.on('statechange', ({ state }) => states.push(state));
      const first = speech.dispose();
      expect(speech.state).toBe('disposed');
      expect(speech.dispose()).toBe(first);
      await first;
      expect(states).toEqual(['disposed']);
      expect((speech.context as unknown as TestAudioContext).closed).toBe(1);
      expect(() => speech.update(0)).not.toThrow();
      await expect(speech.connect(pushSource())).rejects.toThrow(/INVALID_STATE/);
    } finally {
      (globalThis as { AudioContext?: unknown }).AudioContext = original;
    }
  });

  it('an aborted create() rejects with INVALID_STATE and opens no AudioContext', async () => {
    const original = (globalThis as { AudioContext?: unknown }).AudioContext;
    (globalThis as { AudioContext?: unknown }).AudioContext = TestAudioContext;
    try {
      const before = TestAudioContext.created;
      const abort = new AbortController();
      const creating = SpeechFace.create({ model: randomDefault, signal: abort.signal });
      abort.abort();
      const error = await rejection(creating);
      expect(isSpeechFaceError(error, 'INVALID_STATE')).toBe(true);
      expect(String(error)).toContain('aborted by its options.signal');
      expect(TestAudioContext.created).toBe(before);
    } finally {
      (globalThis as { AudioContext?: unknown }).AudioContext = original;
    }
  });
});
