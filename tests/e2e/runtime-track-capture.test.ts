// The live capture without an AudioWorklet in real Chromium (src/sources/trackCapture.ts, trackFrameCapture.ts): a
// track's AudioData frames read in the analysis Worker give the capture worklet's chunks and FAP frames for the same
// samples; the microphone takes that path by default ('auto') and the worklet with `liveCapture: 'worklet'`; a rate
// the resampler cannot take is a typed error. What each capture costs per thread is measured by
// `node scripts/bench-runtime.mjs --thread-cost`, not asserted here.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { launchChromium } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from './runtime-server.ts';
import { openRuntimePage } from './runtimeTestPage.ts';

/** Largest |track − worklet| sample or FAP value allowed: the same float32 arithmetic on the same samples. */
const TOLERANCE = 1e-6;

interface Fixture {
  /** Per capture: each chunk's first sample and length, and its samples. */
  chunks: Record<'worklet' | 'track', { firstSample: number; samples: number[] }[]>;
  /** Per capture: the Worker's frames (index, time from the first frame, s, and every FAP value). */
  frames: Record<'worklet' | 'track', { index: number; time: number; values: number[] }[]>;
  /** The Worker's error for frames at 100 kHz: code and message. */
  rateError: { code: string; problem: string } | undefined;
}

type TestWindow = Window & {
  trackCaptureTest: {
    workletUrl: string;
    readTrackFrames: typeof import('../../src/sources/trackFrameCapture.ts').readTrackFrames;
  };
};

interface MicrophoneRun {
  /** AudioWorkletNodes created while the microphone was connected. */
  workletNodes: number;
  frames: number;
  errors: string[];
  /** `latency.algorithmicSeconds` while connected, and the AudioContext's rate, Hz. */
  algorithmicSeconds: number;
  contextRateHz: number;
}

describe('the live capture of a track in the Worker, in Chromium', () => {
  let server: ViteDevServer;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  let page: Page;
  let fixture: Fixture;
  const wav = speechBetweenSilences(0.3);

  beforeAll(async () => {
    let url: string;
    ({ server, url } = await startRuntimeServer());
    ({ browser, close } = await launchChromium({ fakeMicrophoneWav: wav.path }));
    page = await openRuntimePage(browser, url);
    // The worklet's URL and the Worker's track reader, loaded as the dev server serves the library's sources.
    await page.addScriptTag({
      type: 'module',
      content:
        "import workletUrl from '/src/audio/captureWorklet.ts?worker&url';\n" +
        "import { readTrackFrames } from '/src/sources/trackFrameCapture.ts';\n" +
        'window.trackCaptureTest = { workletUrl, readTrackFrames };',
    });
    await page.waitForFunction(() => (window as unknown as TestWindow).trackCaptureTest, undefined, {
      timeout: 60_000,
    });
    fixture = await page.evaluate(async (wavUrl) => {
      const sf = window.speechface;
      const { workletUrl, readTrackFrames } = (window as unknown as TestWindow).trackCaptureTest;
      const rateHz = 48_000;
      const sidecarUrl = new URL('/public/models/default.json', location.href).href;
      const model = await sf.loadModel(sidecarUrl, { timeoutSeconds: Infinity });
      const worker = await sf.AnalysisWorker.start(undefined, {
        model: { sidecarUrl },
        wasmPaths: undefined,
        timeoutSeconds: Infinity,
      });
      const bytes = await (await fetch(wavUrl)).arrayBuffer();
      // Whole 10 ms frames and whole render quanta: both captures take every sample.
      const decoded = (await new OfflineAudioContext(1, 1, rateHz).decodeAudioData(bytes)).getChannelData(0);
      const input = decoded.slice(0, decoded.length - (decoded.length % 1920));
      const plan = { targetRateHz: model.timing.sampleRateHz, ...sf.captureChunkPlan(model.timing) };
      type Chunk = { firstSample: number; samples: Float32Array };
      type Frame = { index: number; time: number; values: Float32Array };
      const plain = (frames: Frame[]) =>
        frames.map(({ index, time, values }) => ({ index, time: time - frames[0]!.time, values: [...values] }));
      /** Resolves once `count()` is above 0 and has not grown for 1 s (or after 60 s of page time). */
      const settled = async (count: () => number) => {
        const giveUp = performance.now() + 60_000;
        let last = -1;
        let since = performance.now();
        while (performance.now() < giveUp && !(count() > 0 && performance.now() - since > 1000)) {
          if (count() !== last) [last, since] = [count(), performance.now()];
          await new Promise((resolve) => setTimeout(resolve, 50));
        }
      };
      /** Runs a live job on `port` until its frames stop coming or it fails, then stops it. */
      const liveFrames = async (port: MessagePort) => {
        const frames: Frame[] = [];
        let error: { code: string; problem: string } | undefined;
        const job = worker.live(port, sf.DEFAULT_SPEECH_ACTIVITY, (reply) => {
          if (reply.kind === 'frames') frames.push(...reply.frames);
          else error = { code: reply.code, problem: reply.problem };
        });
        await settled(() => frames.length + (error ? 1 : 0));
        job.stop();
        return { frames, error };
      };

      // The worklet: the samples played into the capture worklet in an OfflineAudioContext at 48 kHz.
      const offline = new OfflineAudioContext(1, input.length, rateHz);
      await offline.audioWorklet.addModule(workletUrl);
      const node = new AudioWorkletNode(offline, 'speechface-capture', {
        numberOfInputs: 1,
        numberOfOutputs: 1,
        outputChannelCount: [1],
        processorOptions: plan,
      });
      const workletChunks: Chunk[] = [];
      const workletMessages: unknown[] = [];
      node.port.onmessage = (event) => {
        workletMessages.push(event.data);
        workletChunks.push({ firstSample: event.data.firstSample, samples: event.data.samples });
      };
      const source = offline.createBufferSource();
      source.buffer = offline.createBuffer(1, input.length, rateHz);
      source.buffer.copyToChannel(input, 0);
      source.connect(node).connect(offline.destination);
      source.start();
      await offline.startRendering();
      await settled(() => workletChunks.length);

      // The track: the same samples as Chromium's microphone frames (10 ms of f32-planar AudioData each), read from
      // a stream, as the Worker reads a MediaStreamTrackProcessor's.
      const audioFrames = (samples: Float32Array, frameRateHz: number) => {
        const frameLength = frameRateHz / 100;
        const frames: AudioData[] = [];
        for (let start = 0; start + frameLength <= samples.length; start += frameLength)
          frames.push(
            new AudioData({
              format: 'f32-planar',
              sampleRate: frameRateHz,
              numberOfFrames: frameLength,
              numberOfChannels: 1,
              timestamp: (start / frameRateHz) * 1e6,
              data: samples.slice(start, start + frameLength),
            }),
          );
        // One frame every 12 ms: slower than real time, so that no frame comes before its stamp (a faster feed
        // would have its early samples dropped, as a device's clock running ahead of the context's).
        return new ReadableStream<AudioData>(
          {
            async pull(controller) {
              await new Promise((resolve) => setTimeout(resolve, 12));
              const next = frames.shift();
              if (next) controller.enqueue(next);
              else controller.close();
            },
          },
          { highWaterMark: 0 },
        );
      };
      const startTrack = (port: MessagePort, readable: ReadableStream<AudioData>) => {
        const clock = { contextTime: 0, epochMs: performance.timeOrigin + performance.now() };
        port.postMessage({ kind: 'track-frames', readable, clock, ...plan }, [readable as unknown as Transferable]);
      };

      // The track's chunks, cut in the page by the module the Worker runs; then both captures' frames in the Worker.
      const trackChunks: Chunk[] = [];
      const clock = { contextTime: 0, epochMs: performance.timeOrigin + performance.now() };
      const reading = readTrackFrames(
        { kind: 'track-frames', readable: audioFrames(input, rateHz), clock, ...plan },
        (message) => trackChunks.push({ firstSample: message.firstSample, samples: message.samples.slice() }),
        (error) => console.error(String(error)),
      );
      await settled(() => trackChunks.length);
      reading.stop();
      const workletChannel = new MessageChannel();
      const workletJob = liveFrames(workletChannel.port2);
      for (const message of workletMessages) workletChannel.port1.postMessage(message);
      const workletFrames = (await workletJob).frames;
      const trackChannel = new MessageChannel();
      const trackJob = liveFrames(trackChannel.port2);
      startTrack(trackChannel.port1, audioFrames(input, rateHz));
      const trackFrames = (await trackJob).frames;

      // A track at 100 kHz, a rate the resampler does not take.
      const rateChannel = new MessageChannel();
      const rateJob = liveFrames(rateChannel.port2);
      startTrack(rateChannel.port1, audioFrames(new Float32Array(100_000), 100_000));
      const rateError = (await rateJob).error;

      worker.terminate();
      await model.dispose();
      const chunks = (list: Chunk[]) =>
        list.map(({ firstSample, samples }) => ({ firstSample, samples: [...samples] }));
      return {
        chunks: { worklet: chunks(workletChunks), track: chunks(trackChunks) },
        frames: { worklet: plain(workletFrames), track: plain(trackFrames) },
        rateError,
      };
    }, servedPath(wav.path));
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  it('cuts a track’s frames into the capture worklet’s chunks, sample for sample', () => {
    const { worklet, track } = fixture.chunks;
    expect(worklet.length).toBeGreaterThan(50);
    expect(track.map((chunk) => [chunk.firstSample, chunk.samples.length])).toEqual(
      worklet.map((chunk) => [chunk.firstSample, chunk.samples.length]),
    );
    let worst = 0;
    worklet.forEach((chunk, k) =>
      chunk.samples.forEach((value, i) => (worst = Math.max(worst, Math.abs(value - track[k]!.samples[i]!)))),
    );
    console.log(`${worklet.length} chunks: largest |track − worklet| sample ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(TOLERANCE);
  });

  it('gives a track read in the Worker the worklet’s FAP frames, one model period apart', () => {
    const { worklet, track } = fixture.frames;
    expect(worklet.length).toBeGreaterThan(40);
    expect(track.map((frame) => frame.index)).toEqual(worklet.map((frame) => frame.index));
    track.forEach((frame, n) => expect(frame.time).toBeCloseTo(worklet[n]!.time, 9));
    let worst = 0;
    worklet.forEach((frame, n) =>
      frame.values.forEach((value, fap) => (worst = Math.max(worst, Math.abs(value - track[n]!.values[fap]!)))),
    );
    console.log(`${worklet.length} frames: largest |track − worklet| FAP value ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(TOLERANCE);
  });

  it('reports a track at a sample rate the resampler cannot take as UNSUPPORTED_SAMPLE_RATE', () => {
    expect(fixture.rateError?.code).toBe('UNSUPPORTED_SAMPLE_RATE');
    expect(fixture.rateError?.problem).toMatch(/track's sample rate 100000 Hz/);
  });

  it('captures the microphone without an AudioWorklet by default, and with one for liveCapture "worklet"', async () => {
    const runs = await page.evaluate(async (modelUrl) => {
      const { SpeechFace, microphoneSource } = window.speechface;
      const run = async (liveCapture: 'auto' | 'worklet'): Promise<MicrophoneRun> => {
        const worklets = window.renderLoop.countAudioWorkletNodes();
        const speech = await SpeechFace.create({ model: modelUrl, loadTimeoutSeconds: Infinity, liveCapture });
        let frames = 0;
        const errors: string[] = [];
        speech.on('frame', () => (frames += 1));
        speech.on('error', (error) => errors.push(error.message));
        await speech.connect(microphoneSource());
        const giveUp = performance.now() + 30_000;
        while (frames < 25 && performance.now() < giveUp) await new Promise((resolve) => setTimeout(resolve, 50));
        const { algorithmicSeconds } = speech.latency;
        const contextRateHz = speech.context.sampleRate;
        await speech.dispose();
        worklets.restore();
        return { workletNodes: worklets.count(), frames, errors, algorithmicSeconds, contextRateHz };
      };
      return { auto: await run('auto'), worklet: await run('worklet') };
    }, servedPath(ENERGY_JAW_MODEL));
    expect(runs.auto).toMatchObject({ workletNodes: 0, errors: [] });
    expect(runs.auto.frames).toBeGreaterThanOrEqual(25);
    expect(runs.worklet).toMatchObject({ workletNodes: 1, errors: [] });
    expect(runs.worklet.frames).toBeGreaterThanOrEqual(25);
    // The track capture's latency counts its 2 ms wake instead of the worklet's render quantum (the resamplers'
    // delays, from the track's rate and the context's, differ by microseconds at most).
    const quantumSeconds = 128 / runs.worklet.contextRateHz;
    expect(runs.auto.algorithmicSeconds - runs.worklet.algorithmicSeconds).toBeCloseTo(0.002 - quantumSeconds, 3);
  });

  it("captures a page's own MediaStream through the capture worklet by default (its track read lagged)", async () => {
    const run = await page.evaluate(async (modelUrl) => {
      const { SpeechFace, mediaStreamSource } = window.speechface;
      const worklets = window.renderLoop.countAudioWorkletNodes();
      const speech = await SpeechFace.create({ model: modelUrl, loadTimeoutSeconds: Infinity });
      const destination = speech.context.createMediaStreamDestination();
      const tone = new OscillatorNode(speech.context, { frequency: 220 });
      tone.connect(destination);
      tone.start();
      let frames = 0;
      speech.on('frame', () => (frames += 1));
      await speech.connect(mediaStreamSource(destination.stream));
      const giveUp = performance.now() + 30_000;
      while (frames < 25 && performance.now() < giveUp) await new Promise((resolve) => setTimeout(resolve, 50));
      tone.stop();
      await speech.dispose();
      worklets.restore();
      return { workletNodes: worklets.count(), frames };
    }, servedPath(ENERGY_JAW_MODEL));
    expect(run.workletNodes).toBe(1);
    expect(run.frames).toBeGreaterThanOrEqual(25);
  });
});
