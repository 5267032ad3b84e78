// The analysis worker in real Chromium: the frames it computes off the main thread equal the main thread's, for a
// whole recording analysed in blocks (sent whole, or as bufferSource sends it: its first block, then parts; and
// SpeechFace playing it through bufferSource), for the same recording pushed as TTS through pushSource, and for
// live capture chunks arriving on a MessagePort as the worklet posts them (the microphone's path), with the shipped
// default model on a speech WAV between silences. And where create() loads the model: in the Worker (no onnxruntime
// session on the main thread; two models in one Worker), on the main thread when the Worker script does not load,
// nowhere when the model is missing (create() fails with the Worker's error).
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { join } from 'node:path';
import { REPOSITORY_ROOT, launchChromium } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from './runtime-server.ts';
import { openRuntimePage } from './runtimeTestPage.ts';

/**
 * Largest |worker − main thread| FAP value allowed, FAP units: float32 rounding of different inference batches
 * (FAP values run to hundreds; measured up to 7e-4).
 */
const TOLERANCE = 1e-2;

interface Frames {
  /** Per frame: index, time (s) and every FAP value. */
  main: { index: number; time: number; values: number[] }[];
  worker: { index: number; time: number; values: number[] }[];
}

describe('the analysis worker in Chromium', () => {
  let server: ViteDevServer;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  let page: Page;
  let recording: Frames;
  let parts: Frames;
  let live: Frames;
  let played: Frames;
  let pushed: Frames;
  /** onnxruntime sessions the main thread created during each push run. */
  let mainThreadSessions: { worker: number; main: number };
  const warnings: string[] = [];
  const wav = speechBetweenSilences(0.5);

  beforeAll(async () => {
    let url: string;
    ({ server, url } = await startRuntimeServer());
    ({ browser, close } = await launchChromium());
    page = await openRuntimePage(browser, url);
    const errors: string[] = [];
    page.on('pageerror', (error) => errors.push(String(error)));
    page.on('console', (message) => {
      if (message.type() === 'warning') warnings.push(message.text());
    });
    ({ recording, parts, live } = await page.evaluate(async (wavUrl) => {
      const sf = window.speechface;
      const sidecarUrl = new URL('/public/models/default.json', location.href).href;
      const model = await sf.loadModel(sidecarUrl, { timeoutSeconds: Infinity });
      const worker = await sf.AnalysisWorker.start(undefined, {
        model: { sidecarUrl },
        wasmPaths: undefined,
        timeoutSeconds: Infinity,
      });
      const plain = (frames: { index: number; time: number; values: Float32Array }[]) =>
        frames.map(({ index, time, values }) => ({ index, time, values: [...values] }));
      const bytes = await (await fetch(wavUrl)).arrayBuffer();
      const fileRate = 44_100;
      const decoded = await new OfflineAudioContext(1, 1, fileRate).decodeAudioData(bytes.slice(0));
      const mono = decoded.getChannelData(0).slice();

      // A whole recording: main thread at once, the worker in blocks of 0.5 s then 4 s (bufferSource's blocks).
      const mainRecording = await sf.analyzeRawAudio(model, mono, fileRate);
      const workerRecording = await new Promise<typeof mainRecording>((resolve, reject) => {
        const frames: typeof mainRecording = [];
        const blocks = { firstBlockSamples: Math.round(0.5 * fileRate), blockSamples: Math.round(4 * fileRate) };
        worker.analyse([mono.slice()], fileRate, blocks, sf.DEFAULT_SPEECH_ACTIVITY, (reply) => {
          if (reply.kind === 'error') return reject(new Error(reply.problem));
          frames.push(...reply.frames);
          if (reply.done) resolve(frames);
        });
      });

      // The same recording sent as bufferSource sends a long one: its first block, then the rest in parts (0.7 s:
      // parts that end inside blocks, so that a block waits for the part that completes it).
      const workerParts = await new Promise<typeof mainRecording>((resolve, reject) => {
        const frames: typeof mainRecording = [];
        const blocks = {
          firstBlockSamples: Math.round(0.5 * fileRate),
          blockSamples: Math.round(4 * fileRate),
          totalSamples: mono.length,
        };
        const job = worker.analyse(
          [mono.slice(0, blocks.firstBlockSamples)],
          fileRate,
          blocks,
          sf.DEFAULT_SPEECH_ACTIVITY,
          (reply) => {
            if (reply.kind === 'error') return reject(new Error(reply.problem));
            frames.push(...reply.frames);
            if (reply.done) resolve(frames);
          },
        );
        const partSamples = Math.round(0.7 * fileRate);
        for (let start = blocks.firstBlockSamples; start < mono.length; start += partSamples)
          job.append([mono.slice(start, start + partSamples)]);
      });

      // Live: capture chunks at the model's rate, as the worklet posts them, through a MessagePort to the worker;
      // the main thread's reference is the FAP stream fed the same chunks (what the main-thread live path does).
      const modelRate = model.timing.sampleRateHz;
      const atModelRate = (
        await new OfflineAudioContext(1, 1, modelRate).decodeAudioData(bytes.slice(0))
      ).getChannelData(0);
      // The capture worklet's chunks: one per output frame, each ending where its frame completes.
      const plan = sf.captureChunkPlan(model.timing);
      const chunkLength = (k: number) => sf.planChunkSamples(plan, k);
      const captureStartTime = 12.5;
      const reference = sf.createFapStream(model);
      reference.reset(captureStartTime);
      const mainLive: typeof mainRecording = [];
      const channel = new MessageChannel();
      const workerLive: typeof mainRecording = [];
      const job = worker.live(channel.port2, sf.DEFAULT_SPEECH_ACTIVITY, (reply) => {
        if (reply.kind === 'frames') workerLive.push(...reply.frames);
      });
      for (let k = 0, start = 0; start + chunkLength(k) <= atModelRate.length; start += chunkLength(k), k += 1) {
        const samples = atModelRate.slice(start, start + chunkLength(k));
        mainLive.push(...(await reference.push(samples.slice())));
        const message = {
          kind: 'audio',
          samples,
          firstSample: start,
          captureStartTime,
          postedAtTime: 0,
        };
        channel.port1.postMessage(message);
      }
      // Guard: 60 s of page time for the worker's frames to catch up.
      const giveUp = performance.now() + 60_000;
      while (workerLive.length < mainLive.length && performance.now() < giveUp)
        await new Promise((resolve) => setTimeout(resolve, 20));
      job.stop();
      worker.terminate();
      await model.dispose();
      return {
        recording: { main: plain(mainRecording), worker: plain(workerRecording) },
        parts: { main: plain(mainRecording), worker: plain(workerParts) },
        live: { main: plain(mainLive), worker: plain(workerLive) },
      };
    }, servedPath(wav.path)));
    // The public path: SpeechFace (the default model) playing the WAV through bufferSource, with the worker (the
    // default) and on the main thread; the 'frame' events of each, times from the first frame.
    played = await page.evaluate(async (wavUrl) => {
      const { SpeechFace, bufferSource } = window.speechface;
      const play = async (analysisThread: 'worker' | 'main') => {
        const speech = await SpeechFace.create({ analysisThread, loadTimeoutSeconds: Infinity });
        const frames: { index: number; time: number; values: number[] }[] = [];
        speech.on('frame', ({ index, time, values }) => frames.push({ index, time, values: [...values] }));
        let endedAt = Infinity;
        speech.on('sourceend', () => (endedAt = speech.context.currentTime));
        await speech.connect(bufferSource(wavUrl));
        await window.renderUntil(speech, (shown) => shown.time > endedAt);
        await speech.dispose();
        return frames.map((frame) => ({ ...frame, time: frame.time - frames[0]!.time }));
      };
      return { worker: await play('worker'), main: await play('main') };
    }, servedPath(wav.path));
    // The same WAV as TTS: its samples pushed through pushSource in 0.3 s chunks (all appended before the first is
    // analysed, then flush: one utterance), with the worker (the default) and on the main thread.
    // The main thread's onnxruntime sessions are counted (the page's onnxruntime-web is the library's).
    ({ mainThreadSessions, ...pushed } = await page.evaluate(async (wavUrl) => {
      const { SpeechFace, pushSource, configureOnnxRuntime } = window.speechface;
      const { InferenceSession } = configureOnnxRuntime();
      const sessions = { worker: 0, main: 0 };
      let counting: keyof typeof sessions = 'worker';
      const create = InferenceSession.create.bind(InferenceSession);
      InferenceSession.create = ((...args: Parameters<typeof create>) => {
        sessions[counting] += 1;
        return create(...args);
      }) as typeof InferenceSession.create;
      const bytes = await (await fetch(wavUrl)).arrayBuffer();
      const fileRate = 44_100;
      const samples = (await new OfflineAudioContext(1, 1, fileRate).decodeAudioData(bytes)).getChannelData(0);
      const push = async (analysisThread: 'worker' | 'main') => {
        counting = analysisThread;
        const speech = await SpeechFace.create({ analysisThread, loadTimeoutSeconds: Infinity });
        const frames: { index: number; time: number; values: number[] }[] = [];
        speech.on('frame', ({ index, time, values }) => frames.push({ index, time, values: [...values] }));
        let endedAt = Infinity;
        speech.on('sourceend', () => (endedAt = speech.context.currentTime));
        const tts = pushSource();
        await speech.connect(tts);
        const chunk = Math.round(0.3 * fileRate);
        const appended: Promise<void>[] = [];
        for (let start = 0; start < samples.length; start += chunk)
          appended.push(tts.append(samples.slice(start, start + chunk), fileRate));
        await Promise.all([...appended, tts.flush()]);
        await window.renderUntil(speech, (shown) => shown.time > endedAt);
        await speech.dispose();
        return frames.map((frame) => ({ ...frame, time: frame.time - frames[0]!.time }));
      };
      const frames = { worker: await push('worker'), main: await push('main') };
      InferenceSession.create = create;
      return { ...frames, mainThreadSessions: sessions };
    }, servedPath(wav.path)));
    expect(errors).toEqual([]);
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  const largestDifference = ({ main, worker }: Frames): number => {
    let worst = 0;
    main.forEach((frame, n) =>
      frame.values.forEach((value, fap) => (worst = Math.max(worst, Math.abs(value - worker[n]!.values[fap]!)))),
    );
    return worst;
  };

  it('gives a whole recording analysed in blocks the main thread’s frames, with their indices and times', () => {
    expect(recording.main.length).toBeGreaterThan(50);
    expect(recording.worker.map((frame) => [frame.index, frame.time])).toEqual(
      recording.main.map((frame) => [frame.index, frame.time]),
    );
    const worst = largestDifference(recording);
    console.log(
      `recording, ${recording.main.length} frames: largest |worker − main| ${worst.toExponential(2)} FAP units`,
    );
    expect(worst).toBeLessThan(TOLERANCE);
  });

  it('gives a recording sent in parts after its first block the main thread’s frames', () => {
    expect(parts.worker.map((frame) => [frame.index, frame.time])).toEqual(
      parts.main.map((frame) => [frame.index, frame.time]),
    );
    expect(largestDifference(parts)).toBeLessThan(TOLERANCE);
  });

  /** SpeechFace's 'frame' events with the worker equal the main thread's: indices, times from the first, values. */
  const expectSameFrameEvents = (frames: Frames, label: string): void => {
    expect(warnings.filter((text) => text.includes('main thread'))).toEqual([]);
    expect(frames.main.length).toBeGreaterThan(50);
    expect(frames.worker.map((frame) => [frame.index, frame.time.toFixed(6)])).toEqual(
      frames.main.map((frame) => [frame.index, frame.time.toFixed(6)]),
    );
    const worst = largestDifference(frames);
    console.log(`${label}, ${frames.main.length} frames: largest |worker − main| ${worst.toExponential(2)} FAP units`);
    expect(worst).toBeLessThan(TOLERANCE);
  };

  it('plays a bufferSource with the worker by default, with the main-thread path’s frame events', () => {
    expectSameFrameEvents(played, 'bufferSource');
  });

  it('analyses a pushSource in the worker by default, with the main-thread path’s frame events', () => {
    expectSameFrameEvents(pushed, 'pushSource');
  });

  it('creates no onnxruntime session on the main thread with the worker (one per shipped model with analysisThread "main")', () => {
    expect(mainThreadSessions).toEqual({ worker: 0, main: 2 }); // the shipped live and playback models
  });

  it('gives live capture chunks from a MessagePort the main thread’s frames, on the capture clock', () => {
    expect(live.main.length).toBeGreaterThan(50);
    expect(live.worker.map((frame) => [frame.index, frame.time])).toEqual(
      live.main.map((frame) => [frame.index, frame.time]),
    );
    const worst = largestDifference(live);
    console.log(`live, ${live.main.length} frames: largest |worker − main| ${worst.toExponential(2)} FAP units`);
    expect(worst).toBeLessThan(TOLERANCE);
  });

  /** `create(options)` on the page: its outcome, and the onnxruntime sessions the main thread created meanwhile. */
  const createCountingSessions = (options: { workerUrl?: string; model?: string }) =>
    page.evaluate(async (options) => {
      const { SpeechFace, configureOnnxRuntime, isSpeechFaceError } = window.speechface;
      const { InferenceSession } = configureOnnxRuntime();
      let sessions = 0;
      const create = InferenceSession.create.bind(InferenceSession);
      InferenceSession.create = ((...args: Parameters<typeof create>) => {
        sessions += 1;
        return create(...args);
      }) as typeof InferenceSession.create;
      try {
        const speech = await SpeechFace.create({ ...options, loadTimeoutSeconds: Infinity });
        const mainThreadModel = typeof (speech.model as { run?: unknown }).run === 'function';
        await speech.dispose();
        return { outcome: 'resolved', mainThreadModel, sessions };
      } catch (error) {
        return { outcome: isSpeechFaceError(error) ? error.code : String(error), sessions };
      } finally {
        InferenceSession.create = create;
      }
    }, options);

  it('starts one analysis Worker for two different models (a live and a playback one)', async () => {
    const before = warnings.length;
    const started = await page.evaluate(
      async ({ live, playback }) => {
        const { SpeechFace } = window.speechface;
        const PageWorker = window.Worker;
        let workers = 0;
        window.Worker = class extends PageWorker {
          constructor(...args: ConstructorParameters<typeof Worker>) {
            super(...args);
            workers += 1;
          }
        };
        try {
          const speech = await SpeechFace.create({ model: { live, playback }, loadTimeoutSeconds: Infinity });
          const names = { live: speech.models.live.sidecar.name, playback: speech.models.playback.sidecar.name };
          await speech.dispose();
          return { workers, names };
        } finally {
          window.Worker = PageWorker;
        }
      },
      {
        live: servedPath(ENERGY_JAW_MODEL),
        playback: servedPath(join(REPOSITORY_ROOT, 'tests/fixtures/models/random-default.json')),
      },
    );
    expect(started.workers).toBe(1);
    expect(started.names.live).not.toBe(started.names.playback);
    expect(warnings.slice(before)).toEqual([]);
  });

  // Last in the file: the tests above check that no fallback warning was logged.
  it('loads the model on the main thread when the Worker script does not load, warning once with the fix', async () => {
    const before = warnings.length;
    expect(await createCountingSessions({ workerUrl: '/no-such-analysis-worker.js' })).toEqual({
      outcome: 'resolved',
      mainThreadModel: true,
      sessions: 2, // the shipped live and playback models
    });
    const fallback = warnings.slice(before).filter((text) => text.includes('main thread'));
    expect(fallback).toHaveLength(1);
    expect(fallback[0]).toContain('options.workerUrl');
  });

  it('fails create() with the Worker’s MODEL_LOAD_FAILED for a missing model, loading nothing on the main thread', async () => {
    const before = warnings.length;
    expect(await createCountingSessions({ model: '/public/models/no-such-model.json' })).toEqual({
      outcome: 'MODEL_LOAD_FAILED',
      sessions: 0,
    });
    expect(warnings.slice(before)).toEqual([]);
  });
});
