// What the runtime's browser tests and scripts/bench-runtime.ts record in the page (tests/e2e/runtime-page.html):
// one recorder per source kind, so that the tests assert what the schedule says and the benchmark prints what the
// wall clock did, from the same run of the same code. Every loop ends on a condition of the audio clock, with a
// generous guard that stops it (and lets the test's assertions say what is missing) instead of hanging.
import type { Page } from 'playwright-core';
import type { Page as PuppeteerPage } from 'puppeteer-core';

/**
 * A page in Chromium (playwright-core) or in Firefox (puppeteer-core, tests/e2e/firefox.ts): the recorders only call
 * `evaluate(function, argument)`, which both take alike.
 */
export type RecorderPage = Page | PuppeteerPage;

export interface PlaybackRecord {
  /** Model frames as `update` reached them: context time (s) and FAP 3 (FAP units). */
  frames: { time: number; jaw: number }[];
  /**
   * Every requestAnimationFrame: page time (ms), display time (context s) and FAP 3 shown by `update`, and the RMS
   * level (full scale 1) of the audio the analyser saw rendered at that moment.
   */
  ticks: { pageMs: number; displayTime: number; jaw: number; level: number }[];
  speechEvents: { kind: string; time: number }[];
  /** The AudioBufferSourceNode's start: the context time it was scheduled for, and the context time when asked, s. */
  scheduledStart: { when: number; contextTime: number };
  /** The decoded buffer's length, s. */
  durationSeconds: number;
  /** First and last sample (s into the buffer) whose 256-sample RMS exceeds −40 dBFS: where speech is. */
  onsetSeconds: number;
  offsetSeconds: number;
  outputLatencySeconds: number;
  frameRateHz: number;
  sourceEnded: boolean;
  states: string[];
}

/**
 * Plays `wavUrl` through `bufferSource` with the model at `modelUrl`, calling `update` at every animation frame
 * until the source has ended and the display clock has passed its last model frame.
 */
export function recordPlayback(page: RecorderPage, modelUrl: string, wavUrl: string): Promise<PlaybackRecord> {
  return (page as Page).evaluate(
    async ({ modelUrl, wavUrl }) => {
      const { SpeechFace, bufferSource } = window.speechface;
      // No load timeout: a loaded machine may take longer than the default 30 s (the hook timeout still ends a hang).
      const speech = await SpeechFace.create({ model: modelUrl, loadTimeoutSeconds: Infinity });
      const states: string[] = [speech.state];
      speech.on('statechange', ({ state }) => states.push(state));
      const frames: { time: number; jaw: number }[] = [];
      speech.on('frame', (frame) => frames.push({ time: frame.time, jaw: frame.values[3] ?? NaN }));
      const speechEvents: { kind: string; time: number }[] = [];
      speech.on('speechstart', ({ time }) => speechEvents.push({ kind: 'speechstart', time }));
      speech.on('speechend', ({ time }) => speechEvents.push({ kind: 'speechend', time }));
      let sourceEnded = false;
      speech.on('sourceend', () => (sourceEnded = true));

      // The onset as an analyser sees it: the first 256-sample window above -40 dBFS RMS.
      const bytes = await (await fetch(wavUrl)).arrayBuffer();
      const decoded = await speech.context.decodeAudioData(bytes.slice(0));
      const samples = decoded.getChannelData(0);
      let onset = NaN;
      let offset = NaN;
      for (let i = 256; i < samples.length; i += 16) {
        let sum = 0;
        for (let k = i - 256; k < i; k += 1) sum += samples[k]! * samples[k]!;
        if (Math.sqrt(sum / 256) > 0.01) {
          if (Number.isNaN(onset)) onset = i / decoded.sampleRate;
          offset = i / decoded.sampleRate;
        }
      }

      const startsBefore = window.scheduledStarts.length;
      await speech.connect(bufferSource(decoded));
      const scheduledStart = window.scheduledStarts[startsBefore] ?? { when: NaN, contextTime: NaN };
      const node = window.playedNodes[window.playedNodes.length - 1]!;
      const analyser = speech.context.createAnalyser();
      analyser.fftSize = 256;
      node.connect(analyser);
      const scratch = new Float32Array(256);
      const frameRateHz = speech.model.sidecar.output.frameRateHz;
      const lastFrameTime = scheduledStart.when + (Math.ceil(decoded.duration * frameRateHz - 1e-9) - 1) / frameRateHz;
      // Guard: 30 s of context time past the end means the display clock or 'sourceend' never came.
      const giveUpContextTime = scheduledStart.when + decoded.duration + 30;
      const ticks: PlaybackRecord['ticks'] = [];
      await window.renderUntil(speech, (shown, nowMs) => {
        analyser.getFloatTimeDomainData(scratch);
        let sum = 0;
        for (const value of scratch) sum += value * value;
        ticks.push({
          pageMs: nowMs,
          displayTime: shown.time,
          jaw: shown.values[3] ?? NaN,
          level: Math.sqrt(sum / 256),
        });
        const done = sourceEnded && shown.time > lastFrameTime;
        return done || !(speech.context.currentTime < giveUpContextTime);
      });
      const result = {
        frames,
        ticks,
        speechEvents,
        scheduledStart,
        durationSeconds: decoded.duration,
        onsetSeconds: onset,
        offsetSeconds: offset,
        outputLatencySeconds: speech.context.outputLatency ?? 0,
        frameRateHz,
        sourceEnded,
        states,
      };
      await speech.dispose();
      return result;
    },
    { modelUrl, wavUrl },
  );
}

export interface LiveRecord {
  /** Model frames as they arrived: capture-clock time (context s) and FAP 3 (FAP units). */
  frames: { time: number; jaw: number }[];
  speechEvents: { kind: string; time: number }[];
  /** `speech.latency` at the end, s. */
  latency: { algorithmicSeconds: number; processingSeconds: number; outputSeconds: number; totalSeconds: number };
  contextRateHz: number;
  frameRateHz: number;
  /** Page time the recording took, s (for the benchmark's throughput figure only). */
  recordedSeconds: number;
  /** `error` events of the SpeechFace. */
  errors: string[];
  /** `latency.totalSeconds` at every rendered frame, ms. */
  latencies: number[];
}

/**
 * Listens to the (fake) microphone with the model at `modelUrl` until its frames span `frameSeconds` of the capture
 * clock, calling `update` at every animation frame, with features and inference on `analysisThread` (default the
 * worker) and the capture `liveCapture` picks (default 'auto': the track read in the worker). Stops early (with
 * fewer frames) after `guardSeconds` of page time.
 */
export function recordMicrophone(
  page: RecorderPage,
  modelUrl: string,
  frameSeconds: number,
  options: { guardSeconds?: number; analysisThread?: 'worker' | 'main'; liveCapture?: 'auto' | 'worklet' } = {},
): Promise<LiveRecord> {
  const { guardSeconds = 60 + 4 * frameSeconds, analysisThread = 'worker', liveCapture = 'auto' } = options;
  return (page as Page).evaluate(
    async ({ modelUrl, frameSeconds, guardSeconds, analysisThread, liveCapture }) => {
      const { SpeechFace, microphoneSource } = window.speechface;
      // No load timeout: a loaded machine may take longer than the default 30 s (the hook timeout still ends a hang).
      const speech = await SpeechFace.create({
        model: modelUrl,
        loadTimeoutSeconds: Infinity,
        analysisThread,
        liveCapture,
      });
      const frames: { time: number; jaw: number }[] = [];
      speech.on('frame', (frame) => frames.push({ time: frame.time, jaw: frame.values[3] ?? NaN }));
      const speechEvents: { kind: string; time: number }[] = [];
      speech.on('speechstart', ({ time }) => speechEvents.push({ kind: 'speechstart', time }));
      speech.on('speechend', ({ time }) => speechEvents.push({ kind: 'speechend', time }));
      const errors: string[] = [];
      speech.on('error', (error) => errors.push(error.message));
      await speech.connect(microphoneSource());
      const started = performance.now();
      const latencies: number[] = [];
      await window.renderUntil(speech, (_, nowMs) => {
        latencies.push(Math.round(speech.latency.totalSeconds * 1000));
        const span = frames.length > 0 ? frames[frames.length - 1]!.time - frames[0]!.time : 0;
        return span >= frameSeconds || nowMs - started > guardSeconds * 1000;
      });
      const result = {
        frames,
        speechEvents,
        latency: speech.latency,
        contextRateHz: speech.context.sampleRate,
        frameRateHz: speech.model.sidecar.output.frameRateHz,
        recordedSeconds: (performance.now() - started) / 1000,
        errors,
        latencies,
      };
      await speech.dispose();
      return result;
    },
    { modelUrl, frameSeconds, guardSeconds, analysisThread, liveCapture },
  );
}
