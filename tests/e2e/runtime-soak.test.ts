// Long runs in real Chromium, with the heap read through the DevTools protocol after a full garbage collection:
// 1000 SpeechFace create → connect → dispose cycles, and minutes of TTS streaming driven faster than real time by
// an OfflineAudioContext (tests/e2e/streamingSoak.ts). Heap is not time: the bounds are on bytes left after GC,
// generous against a leak of one frame buffer per cycle; face-versus-sound drift comes from the audio schedule.
// And a minute of capture chunks through the analysis Worker's live path (tests/e2e/workerSoakRun.ts), the Worker's
// heap read the same way. The 30-minute streams are `npm run bench:soak` and `npm run bench:soak -- --worker`.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { launchChromium } from './browser.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from './runtime-server.ts';
import { measureHeap, openRuntimePage, type HeapUsage } from './runtimeTestPage.ts';
import { describeSoak, runStreamingSoak } from './streamingSoakRun.ts';
import { describeWorkerSoak, runWorkerSoak } from './workerSoakRun.ts';

const MB = 1024 * 1024;

describe('long runs in Chromium', () => {
  let server: ViteDevServer;
  let url: string;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  let page: Page;
  const pageErrors: string[] = [];
  const modelUrl = servedPath(ENERGY_JAW_MODEL);

  beforeAll(async () => {
    ({ server, url } = await startRuntimeServer());
    ({ browser, close } = await launchChromium());
    page = await openRuntimePage(browser, url);
    page.on('pageerror', (error) => pageErrors.push(String(error)));
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  it('keeps the heap flat over 1000 create → connect → dispose cycles', async () => {
    const cdp = await browser.newCDPSession(page);
    const batches = 10;
    const cyclesPerBatch = 100;
    const heaps: HeapUsage[] = [];
    const states = new Set<string>();
    for (let batch = 0; batch < batches; batch += 1) {
      const ended = await page.evaluate(
        async ({ modelUrl, cycles }) => {
          const { SpeechFace, pushSource } = window.speechface;
          // The model's files fetched once: every fetch under DevTools grows Blink's heap a little (a plain fetch
          // loop does too), which would hide what the library keeps.
          const sidecar: unknown = await (await fetch(modelUrl)).json();
          const onnx = await (await fetch(modelUrl.replace(/\.json$/, '.onnx'))).arrayBuffer();
          const chunk = new Float32Array(1600).map((_, i) => 0.3 * Math.sin(i / 5)); // 0.1 s at 16 kHz
          const states: string[] = [];
          for (let cycle = 0; cycle < cycles; cycle += 1) {
            // Its own AudioContext, closed by dispose; the main thread's analysis: each SpeechFace's analysis Worker
            // takes about a second to start (the Worker's heap is the live soak's below).
            const speech = await SpeechFace.create({ model: { sidecar, onnx }, analysisThread: 'main' });
            const tts = pushSource();
            await speech.connect(tts);
            await tts.append(chunk, 16000);
            speech.update(1 / 60);
            await speech.dispose();
            states.push(speech.state);
          }
          window.playedNodes.length = 0; // the test page's own records
          window.scheduledStarts.length = 0;
          return [...new Set(states)];
        },
        { modelUrl, cycles: cyclesPerBatch },
      );
      for (const state of ended) states.add(state);
      heaps.push(await measureHeap(cdp));
    }
    await cdp.detach();
    const javaScriptMB = heaps.map((heap) => heap.javaScriptBytes / MB);
    const embedderMB = heaps.map((heap) => heap.embedderBytes / MB);
    console.log(
      `create/connect/dispose × ${batches * cyclesPerBatch}: JavaScript heap after GC per 100 cycles ` +
        `${javaScriptMB.map((mb) => mb.toFixed(2)).join(', ')} MB; Blink heap ${embedderMB.map((mb) => mb.toFixed(2)).join(', ')} MB`,
    );
    expect([...states]).toEqual(['disposed']);
    // After the first 100 (warm-up: onnxruntime-web's runtime), 900 cycles may add at most 1.5 MB: 1.7 kB a
    // cycle, less than one instance's model (6 kB). Measured: 0.35 MB, all in the first 500 (code warming up).
    expect(javaScriptMB[javaScriptMB.length - 1]! - javaScriptMB[0]!).toBeLessThan(1.5);
    expect(embedderMB[embedderMB.length - 1]! - embedderMB[0]!).toBeLessThan(1);
    expect(pageErrors).toEqual([]);
  });

  it('streams 3 minutes of TTS at many times real time with a flat heap and no drift between face and sound', async () => {
    const summary = await runStreamingSoak(browser, page, { modelUrl, totalSeconds: 180, segmentSeconds: 30 });
    console.log(`streaming soak: ${describeSoak(summary)}`);
    const { progress } = summary;
    // Every chunk was scheduled right after the one before, in one utterance (the queue never ran dry).
    expect(progress.utterances).toBe(1);
    expect(progress.maxScheduleError).toBeLessThan(1e-6);
    expect(progress.frames).toBeGreaterThanOrEqual(180 * 25 - 5);
    // The face opened in every burst and rested in every silence, and showed only finite values.
    expect(progress.bursts.length).toBeGreaterThanOrEqual(89);
    expect(progress.minJawInBursts).toBeGreaterThan(300);
    expect(progress.maxJawInSilence).toBeLessThan(5);
    expect(progress.allFinite).toBe(true);
    // Face against sound: the same offset at the last burst as at the first, to within one sample of the 8 kHz
    // context (0.125 ms) and a little for its playback interpolation.
    expect(summary.driftMs).toBeLessThan(0.5);
    // Heap after GC: flat from the first 30 s to the end.
    expect(summary.heapEndMB - summary.heapStartMB).toBeLessThan(2);
    expect(summary.heapMaxMB - summary.heapStartMB).toBeLessThan(4);
    expect(pageErrors).toEqual([]);
  });

  it('streams a minute of capture chunks through the analysis Worker with every frame back and its heap flat', async () => {
    const summary = await runWorkerSoak(browser, page, { sidecarUrl: modelUrl, totalSeconds: 60, segmentSeconds: 15 });
    console.log(`worker soak: ${describeWorkerSoak(summary)}`);
    // One frame per capture chunk (the chunk plan ends each chunk where a frame completes), none lost or doubled.
    expect(summary.frames).toBe(summary.expectedFrames);
    expect(summary.frames).toBeGreaterThanOrEqual(60 * 25 - 5);
    // The energy→jaw model opened the jaw inside the bursts and kept it shut in the silences.
    expect(summary.openInBursts).toBeGreaterThanOrEqual(summary.bursts);
    expect(summary.maxJawInSilence).toBeLessThan(5);
    // Heap after GC: flat from the first 15 s to the end, in the Worker and on the page (measured: +0.04 MB in the
    // Worker and +0.02 MB on the page from 10 s to 20 s of audio).
    expect(summary.workerHeapEndMB - summary.workerHeapStartMB).toBeLessThan(0.5);
    expect(summary.workerHeapMaxMB - summary.workerHeapStartMB).toBeLessThan(1);
    expect(summary.pageHeapEndMB - summary.pageHeapStartMB).toBeLessThan(0.5);
    expect(pageErrors).toEqual([]);
  });
});
