// The push (TTS) and media-element sources in real Chromium, with the deterministic energy→jaw model: chunks pushed
// faster than real time play back to back with continuous frames, interrupt stops at once, and an <audio> element
// is followed through the worklet with its sound delayed into sync.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { launchChromium } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from './runtime-server.ts';

describe('push and media-element sources in Chromium', () => {
  let server: ViteDevServer;
  let url: string;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  let page: Page;
  let modelUrl: string;
  const silenceSeconds = 0.8;
  const wav = speechBetweenSilences(silenceSeconds);

  beforeAll(async () => {
    modelUrl = servedPath(ENERGY_JAW_MODEL);
    ({ server, url } = await startRuntimeServer());
    ({ browser, close } = await launchChromium());
    page = await browser.newPage();
    await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 120_000 });
    await page.waitForFunction(() => window.pageReady === true, undefined, { timeout: 120_000 });
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  it('plays pushed chunks back to back with continuous frames, and opens the mouth where the speech is', async () => {
    const record = await page.evaluate(
      async ({ modelUrl, wavUrl }) => {
        const { SpeechFace, pushSource } = window.speechface;
        const speech = await SpeechFace.create({ model: modelUrl });
        const frames: { time: number; jaw: number }[] = [];
        speech.on('frame', (frame) => frames.push({ time: frame.time, jaw: frame.values[3] ?? NaN }));
        let ended = false;
        speech.on('sourceend', () => (ended = true));
        const decoded = await speech.context.decodeAudioData(await (await fetch(wavUrl)).arrayBuffer());
        const samples = decoded.getChannelData(0);
        const tts = pushSource();
        await speech.connect(tts);
        const chunk = Math.round(decoded.sampleRate * 0.1); // 100 ms chunks, pushed as fast as they come
        const pushing = (async () => {
          for (let i = 0; i < samples.length; i += chunk)
            await tts.append(samples.slice(i, i + chunk), decoded.sampleRate);
          await tts.flush();
        })();
        await new Promise<void>((resolve) => {
          let last = performance.now();
          const tick = (): void => {
            const now = performance.now();
            speech.update((now - last) / 1000);
            last = now;
            if (ended) resolve();
            else requestAnimationFrame(tick);
          };
          requestAnimationFrame(tick);
        });
        await pushing;
        await speech.dispose();
        return { frames, frameRateHz: speech.model.sidecar.output.frameRateHz };
      },
      { modelUrl, wavUrl: servedPath(wav.path) },
    );
    const start = record.frames[0]!.time;
    const gaps = record.frames
      .slice(1)
      .filter((f, n) => Math.abs(f.time - record.frames[n]!.time - 1 / record.frameRateHz) > 1e-6);
    expect(gaps).toEqual([]);
    expect(record.frames.length).toBeGreaterThanOrEqual(Math.ceil(wav.totalSeconds * record.frameRateHz) - 2);
    const jawAt = (from: number, to: number) =>
      record.frames.filter((f) => f.time - start >= from && f.time - start < to).map((f) => f.jaw);
    const during = jawAt(silenceSeconds + 0.6, silenceSeconds + 1.2);
    const before = jawAt(0, silenceSeconds - 0.3);
    const mean = (values: number[]) => values.reduce((sum, v) => sum + v, 0) / values.length;
    console.log(`push source: jaw mean ${mean(before).toFixed(1)} before speech, ${mean(during).toFixed(1)} in speech`);
    expect(mean(during)).toBeGreaterThan(200);
    expect(Math.max(...before)).toBeLessThan(20);
  });

  it('stops at once on interrupt: nothing queued, no later frames', async () => {
    const outcome = await page.evaluate(
      async ({ modelUrl, wavUrl }) => {
        const { SpeechFace, pushSource } = window.speechface;
        const speech = await SpeechFace.create({ model: modelUrl });
        const decoded = await speech.context.decodeAudioData(await (await fetch(wavUrl)).arrayBuffer());
        const tts = pushSource();
        await speech.connect(tts);
        await tts.append(decoded.getChannelData(0).slice(), decoded.sampleRate);
        const queuedBefore = tts.queuedSeconds;
        tts.interrupt();
        const queuedAfter = tts.queuedSeconds;
        const interruptedAt = speech.context.currentTime;
        const shown: number[] = [];
        // 60 rendered frames (at least a second of the clock, more on a loaded machine), not a wall-clock window.
        await window.renderUntil(speech, (frame) => shown.push(frame.values[3] ?? NaN) >= 60);
        const result = { queuedBefore, queuedAfter, lastShown: shown[shown.length - 1], interruptedAt };
        await speech.dispose();
        return result;
      },
      { modelUrl, wavUrl: servedPath(wav.path) },
    );
    expect(outcome.queuedBefore).toBeGreaterThan(1); // most of the 6 s clip was still to play
    expect(outcome.queuedAfter).toBe(0);
    expect(outcome.lastShown).toBeLessThan(1);
  });

  it('follows an <audio> element through the worklet, its sound delayed by the live latency', async () => {
    const record = await page.evaluate(
      async ({ modelUrl, wavUrl }) => {
        const { SpeechFace, mediaElementSource } = window.speechface;
        const speech = await SpeechFace.create({ model: modelUrl });
        const element = new Audio(wavUrl);
        element.crossOrigin = 'anonymous';
        await new Promise((resolve) => element.addEventListener('canplaythrough', resolve, { once: true }));
        await speech.connect(mediaElementSource(element));
        const frames: { time: number; jaw: number }[] = [];
        speech.on('frame', (frame) => frames.push({ time: frame.time, jaw: frame.values[3] ?? NaN }));
        const ended = new Promise((resolve) => element.addEventListener('ended', resolve, { once: true }));
        await element.play();
        let endedAt: number | undefined;
        void ended.then(() => (endedAt = performance.now()));
        // Until the element ended and its frames (capture clock) cover it to within half a second: on a loaded
        // machine the last frames arrive after 'ended'. The 30 s guard only ends a stream that never completes.
        await window.renderUntil(speech, (_, nowMs) => {
          const span = frames.length > 1 ? frames[frames.length - 1]!.time - frames[0]!.time : 0;
          return endedAt !== undefined && (span >= element.duration - 0.5 || nowMs - endedAt > 30_000);
        });
        const latency = speech.latency;
        await speech.dispose();
        return { frames, latency };
      },
      { modelUrl, wavUrl: servedPath(wav.path) },
    );
    const jaws = record.frames.map((f) => f.jaw);
    console.log(
      `media element: ${jaws.length} frames, jaw max ${Math.max(...jaws).toFixed(1)}, min ${Math.min(...jaws).toFixed(1)}; ` +
        `face lag after the sync delay ${(record.latency.totalSeconds * 1000).toFixed(1)} ms`,
    );
    expect(jaws.length).toBeGreaterThan(wav.totalSeconds * 25 * 0.8);
    expect(Math.max(...jaws)).toBeGreaterThan(300);
    expect(Math.min(...jaws)).toBeLessThan(5);
    // The sound is delayed by the algorithmic latency + 50 ms; the face lags it further only by processing stalls,
    // which depend on the machine's load: printed above, not asserted.
  });
});
