// A playback source in real Chromium: a speech WAV between silences, analysed ahead and played; the face's
// mouth must open in speech and close in silence, and follow the sound within one model frame.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { launchChromium } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from './runtime-server.ts';

interface PlaybackRecord {
  /** Model frames: context time (s) and FAP 3 (FAP units). */
  frames: { time: number; jaw: number }[];
  /** Every requestAnimationFrame: page time (ms), display time (s), FAP 3 shown, level of the audio rendered now. */
  ticks: { pageMs: number; displayTime: number; jaw: number; level: number }[];
  speechEvents: { kind: string; time: number }[];
  /** Context time at which the buffer's first sample played, s. */
  startTime: number;
  /** First and last sample (s into the buffer) whose 256-sample RMS exceeds −40 dBFS: where speech is. */
  onsetSeconds: number;
  offsetSeconds: number;
  outputLatencySeconds: number;
  frameRateHz: number;
  states: string[];
}

describe('a buffer source in Chromium', () => {
  let server: ViteDevServer;
  let url: string;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  let page: Page;
  let record: PlaybackRecord;
  const silenceSeconds = 1.5;
  const wav = speechBetweenSilences(silenceSeconds);

  beforeAll(async () => {
    const modelPath = ENERGY_JAW_MODEL;
    ({ server, url } = await startRuntimeServer());
    ({ browser, close } = await launchChromium());
    page = await browser.newPage();
    const errors: string[] = [];
    page.on('pageerror', (error) => errors.push(String(error)));
    await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 120_000 });
    await page.waitForFunction(() => window.pageReady === true, undefined, { timeout: 120_000 });
    record = await page.evaluate(
      async ({ modelUrl, wavUrl }) => {
        const { SpeechFace, bufferSource } = window.speechface;
        const speech = await SpeechFace.create({ model: modelUrl });
        const states: string[] = [speech.state];
        speech.on('statechange', ({ state }) => states.push(state));
        const frames: { time: number; jaw: number }[] = [];
        speech.on('frame', (frame) => frames.push({ time: frame.time, jaw: frame.values[3] ?? NaN }));
        const speechEvents: { kind: string; time: number }[] = [];
        speech.on('speechstart', ({ time }) => speechEvents.push({ kind: 'speechstart', time }));
        speech.on('speechend', ({ time }) => speechEvents.push({ kind: 'speechend', time }));
        let ended = false;
        speech.on('sourceend', () => (ended = true));

        // The onset as an analyser sees it: the first 256-sample window above -40 dBFS RMS.
        const bytes = await (await fetch(wavUrl)).arrayBuffer();
        const decoded = await speech.context.decodeAudioData(bytes.slice(0));
        const samples = decoded.getChannelData(0);
        const onsetLevel = 0.01;
        let onset = NaN;
        let offset = NaN;
        for (let i = 256; i < samples.length; i += 16) {
          let sum = 0;
          for (let k = i - 256; k < i; k += 1) sum += samples[k]! * samples[k]!;
          if (Math.sqrt(sum / 256) > onsetLevel) {
            if (Number.isNaN(onset)) onset = i / decoded.sampleRate;
            offset = i / decoded.sampleRate;
          }
        }

        await speech.connect(bufferSource(decoded));
        const node = window.playedNodes[window.playedNodes.length - 1]!;
        const analyser = speech.context.createAnalyser();
        analyser.fftSize = 256;
        node.connect(analyser);
        const scratch = new Float32Array(256);
        const ticks: PlaybackRecord['ticks'] = [];
        await new Promise<void>((resolve) => {
          let last = performance.now();
          const tick = (): void => {
            const now = performance.now();
            const shown = speech.update((now - last) / 1000);
            last = now;
            analyser.getFloatTimeDomainData(scratch);
            let sum = 0;
            for (const value of scratch) sum += value * value;
            ticks.push({
              pageMs: now,
              displayTime: shown.time,
              jaw: shown.values[3] ?? NaN,
              level: Math.sqrt(sum / 256),
            });
            if (ended) resolve();
            else requestAnimationFrame(tick);
          };
          requestAnimationFrame(tick);
        });
        const result = {
          frames,
          ticks,
          speechEvents,
          startTime: frames[0]?.time ?? NaN,
          onsetSeconds: onset,
          offsetSeconds: offset,
          outputLatencySeconds: speech.context.outputLatency ?? 0,
          frameRateHz: speech.model.sidecar.output.frameRateHz,
          states,
        };
        await speech.dispose();
        return result;
      },
      { modelUrl: servedPath(modelPath), wavUrl: servedPath(wav.path) },
    );
    expect(errors).toEqual([]);
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  it('goes idle → running → disposed', () => {
    expect(record.states).toEqual(['idle', 'running', 'disposed']);
  });

  it('emits every model frame of the recording, on the context clock from its start', () => {
    const expected = Math.ceil(wav.totalSeconds * record.frameRateHz - 1e-9);
    expect(record.frames.length).toBeGreaterThanOrEqual(expected - 2); // the last may pass after 'sourceend'
    record.frames.forEach((frame, n) => expect(frame.time - record.startTime).toBeCloseTo(n / record.frameRateHz, 6));
  });

  it('opens the mouth in speech and closes it in silence', () => {
    const at = (from: number, to: number) =>
      record.frames
        .filter((f) => f.time - record.startTime >= from && f.time - record.startTime < to)
        .map((f) => f.jaw);
    const mean = (values: number[]) => values.reduce((sum, v) => sum + v, 0) / values.length;
    const before = at(0, record.onsetSeconds - 0.1);
    const during = at(record.onsetSeconds + 0.1, record.offsetSeconds - 0.1);
    const after = at(record.offsetSeconds + 0.1, wav.totalSeconds);
    console.log(
      `jaw (FAP 3) mean: silence before ${mean(before).toFixed(1)}, speech ${mean(during).toFixed(1)}, silence after ${mean(after).toFixed(1)}`,
    );
    // The energy→jaw test model opens to 400 above −45 dBFS; espeak's short pauses inside speech pull the mean down.
    expect(mean(during)).toBeGreaterThan(200);
    expect(Math.max(...before)).toBeLessThan(20);
    expect(Math.max(...after)).toBeLessThan(20);
  });

  it('reports speech start and end where the speech is', () => {
    const start = record.speechEvents.find((e) => e.kind === 'speechstart');
    const end = record.speechEvents.find((e) => e.kind === 'speechend');
    console.log(
      `speech onset ${record.onsetSeconds.toFixed(3)} s; speechstart at ${(start!.time - record.startTime).toFixed(3)} s`,
    );
    expect(start!.time - record.startTime).toBeGreaterThan(record.onsetSeconds - 0.05);
    expect(start!.time - record.startTime).toBeLessThan(record.onsetSeconds + 0.1);
    console.log(
      `speech offset ${record.offsetSeconds.toFixed(3)} s; speechend at ${(end!.time - record.startTime).toFixed(3)} s`,
    );
    expect(end!.time - record.startTime).toBeGreaterThan(record.offsetSeconds - 0.05);
    expect(end!.time - record.startTime).toBeLessThan(record.offsetSeconds + 0.1);
  });

  it('shows the speech onset within one model frame of when it is heard', () => {
    const onsetTime = record.startTime + record.onsetSeconds;
    // When the face reached the onset: the display clock crosses it between two ticks (interpolated).
    const after = record.ticks.findIndex((tick) => tick.displayTime >= onsetTime);
    const [a, b] = [record.ticks[after - 1]!, record.ticks[after]!];
    const faceMs = a.pageMs + ((onsetTime - a.displayTime) / (b.displayTime - a.displayTime)) * (b.pageMs - a.pageMs);
    // When it was heard: the analyser first sees it rendered, plus the output latency to the speakers.
    const rendered = record.ticks.find((tick) => tick.level > 0.01)!;
    const heardMs = rendered.pageMs + record.outputLatencySeconds * 1000;
    const tickMs = (record.ticks[record.ticks.length - 1]!.pageMs - record.ticks[0]!.pageMs) / record.ticks.length;
    const errorMs = faceMs - heardMs;
    console.log(
      `playback sync: face − heard = ${errorMs.toFixed(1)} ms (one model frame ${(1000 / record.frameRateHz).toFixed(0)} ms, ` +
        `render tick ${tickMs.toFixed(1)} ms, outputLatency ${(record.outputLatencySeconds * 1000).toFixed(1)} ms)`,
    );
    // The analyser only reveals the onset at the first tick after it was rendered: allow that tick's jitter.
    expect(Math.abs(errorMs)).toBeLessThan(1000 / record.frameRateHz + tickMs);
  });

  it('with the shipped default model (the default option), opens the jaw in speech more than in silence', async () => {
    const frames = await page.evaluate(async (wavUrl) => {
      const { SpeechFace, bufferSource } = window.speechface;
      const speech = await SpeechFace.create(); // public/models/default.{json,onnx}
      const frames: { time: number; jaw: number }[] = [];
      speech.on('frame', (frame) => frames.push({ time: frame.time, jaw: frame.values[3] ?? NaN }));
      let ended = false;
      speech.on('sourceend', () => (ended = true));
      await speech.connect(bufferSource(wavUrl));
      await new Promise<void>((resolve) => {
        const tick = (): void => {
          speech.update(1 / 60);
          if (ended) resolve();
          else requestAnimationFrame(tick);
        };
        requestAnimationFrame(tick);
      });
      await speech.dispose();
      return frames;
    }, servedPath(wav.path));
    const start = frames[0]!.time;
    const mean = (from: number, to: number) => {
      const values = frames.filter((f) => f.time - start >= from && f.time - start < to).map((f) => f.jaw);
      return values.reduce((sum, v) => sum + v, 0) / values.length;
    };
    const before = mean(0, record.onsetSeconds - 0.1);
    const during = mean(record.onsetSeconds + 0.1, record.offsetSeconds - 0.1);
    const after = mean(record.offsetSeconds + 0.2, wav.totalSeconds);
    console.log(
      `shipped default model, open_jaw (FAP 3) mean: ${before.toFixed(1)} before, ${during.toFixed(1)} in speech, ` +
        `${after.toFixed(1)} after`,
    );
    expect(frames.every((f) => Number.isFinite(f.jaw))).toBe(true);
    expect(during).toBeGreaterThan(2 * Math.max(before, after));
  });
});
