// Runs streamingSoak.ts's long TTS stream in a test page from Node, in segments, reading the page's heap through
// the DevTools protocol after a full garbage collection between segments; and sums the run up. Shared by
// tests/e2e/runtime-soak.test.ts (a few minutes of audio, asserted) and scripts/bench-soak.ts (30 minutes, printed).
import type { BrowserContext, Page } from 'playwright-core';
import type { SoakProgress, StreamingSoakOptions } from './streamingSoak.ts';
import { measureHeap, type HeapUsage } from './runtimeTestPage.ts';

/** The soak's signal and steps: 22.05 kHz TTS in 100 ms chunks, a 0.3 s burst every 2 s, an 8 kHz context. */
export const SOAK_SIGNAL: Omit<StreamingSoakOptions, 'modelUrl' | 'totalSeconds'> = {
  pushRateHz: 22050,
  contextRateHz: 8000,
  chunkSeconds: 0.1,
  burstPeriodSeconds: 2,
  burstOffsetSeconds: 0.5,
  burstSeconds: 0.3,
};

export interface SoakSummary {
  audioSeconds: number;
  wallSeconds: number;
  /** JavaScript heap after GC (MB): after the first segment (warmed up), at the end, and the largest sample. */
  heapStartMB: number;
  heapEndMB: number;
  heapMaxMB: number;
  /** Blink's heap after GC (MB), same samples. */
  embedderStartMB: number;
  embedderEndMB: number;
  /** Face − sound onset of each burst (ms): the mean, and max − min over the run (the drift). */
  meanOffsetMs: number;
  driftMs: number;
  /** Last burst's offset − first burst's, ms (a trend, if any). */
  trendMs: number;
  progress: SoakProgress;
  /** [audio seconds, JavaScript heap MB] at every sample. */
  heapSamples: [number, number][];
}

const MB = 1024 * 1024;

/** Streams `totalSeconds` of audio, sampling the heap every `segmentSeconds`; the page must be openRuntimePage's. */
export async function runStreamingSoak(
  browser: BrowserContext,
  page: Page,
  options: { modelUrl: string; totalSeconds: number; segmentSeconds: number; onSegment?: (line: string) => void },
): Promise<SoakSummary> {
  const cdp = await browser.newCDPSession(page);
  const soakOptions: StreamingSoakOptions = {
    ...SOAK_SIGNAL,
    modelUrl: options.modelUrl,
    totalSeconds: options.totalSeconds,
  };
  const started = performance.now();
  await page.evaluate(async (soakOptions) => {
    (window as unknown as { soak: unknown }).soak = await window.streamingSoak.StreamingSoak.start(soakOptions);
  }, soakOptions);
  const heaps: { audioSeconds: number; heap: HeapUsage }[] = [];
  let progress: SoakProgress | undefined;
  while (!progress || progress.audioSeconds < options.totalSeconds - 1e-6) {
    progress = await page.evaluate(
      (seconds) => (window as unknown as { soak: import('./streamingSoak.ts').StreamingSoak }).soak.advance(seconds),
      options.segmentSeconds,
    );
    const heap = await measureHeap(cdp);
    heaps.push({ audioSeconds: progress.audioSeconds, heap });
    options.onSegment?.(
      `${progress.audioSeconds.toFixed(0)} s of audio: heap ${(heap.javaScriptBytes / MB).toFixed(2)} MB, ` +
        `${progress.frames} frames, ${progress.bursts.length} bursts, ${((performance.now() - started) / 1000).toFixed(0)} s`,
    );
  }
  progress = await page.evaluate(() =>
    (window as unknown as { soak: import('./streamingSoak.ts').StreamingSoak }).soak.finish(),
  );
  await page.evaluate(() => delete (window as unknown as { soak?: unknown }).soak);
  const wallSeconds = (performance.now() - started) / 1000;
  await cdp.detach();
  const offsets = progress.bursts.map((burst) => (burst.faceTime - burst.soundTime) * 1000);
  const javaScript = heaps.map((sample) => sample.heap.javaScriptBytes / MB);
  return {
    audioSeconds: progress.audioSeconds,
    wallSeconds,
    heapStartMB: javaScript[0]!,
    heapEndMB: javaScript[javaScript.length - 1]!,
    heapMaxMB: Math.max(...javaScript),
    embedderStartMB: heaps[0]!.heap.embedderBytes / MB,
    embedderEndMB: heaps[heaps.length - 1]!.heap.embedderBytes / MB,
    meanOffsetMs: offsets.reduce((sum, offset) => sum + offset, 0) / offsets.length,
    driftMs: Math.max(...offsets) - Math.min(...offsets),
    trendMs: offsets[offsets.length - 1]! - offsets[0]!,
    progress,
    heapSamples: heaps.map((sample, k) => [sample.audioSeconds, javaScript[k]!]),
  };
}

/** One line of figures for a log or the README. */
export function describeSoak(summary: SoakSummary): string {
  const minutes = summary.audioSeconds / 60;
  return (
    `${minutes.toFixed(1)} min of audio in ${summary.wallSeconds.toFixed(0)} s (${(summary.audioSeconds / summary.wallSeconds).toFixed(0)}× real time); ` +
    `heap ${summary.heapStartMB.toFixed(2)} → ${summary.heapEndMB.toFixed(2)} MB (max ${summary.heapMaxMB.toFixed(2)}), ` +
    `Blink heap ${summary.embedderStartMB.toFixed(2)} → ${summary.embedderEndMB.toFixed(2)} MB; ` +
    `${summary.progress.bursts.length} bursts: face − sound ${summary.meanOffsetMs.toFixed(3)} ms, drift (max − min) ` +
    `${(summary.driftMs * 1000).toFixed(2)} µs, trend ${(summary.trendMs * 1000).toFixed(2)} µs; ${summary.progress.frames} frames, ` +
    `${summary.progress.utterances} utterance(s), schedule error ${(summary.progress.maxScheduleError * 1e9).toFixed(1)} ns`
  );
}
