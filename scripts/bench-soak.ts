// Soak benchmark in headless Chromium: 30 minutes (by default) of TTS streamed through a pushSource, driven faster
// than real time by an OfflineAudioContext, with `update` called at every 100 ms step — the same driver as the
// browser test tests/e2e/runtime-soak.test.ts, which runs 3 minutes of it. Prints the JavaScript heap after a full
// garbage collection (read through the DevTools protocol) every minute of audio, then: heap start (after the first
// minute) / end / max, the drift of the face against the sound over the run (per burst: when the jaw crosses half
// open minus when the burst's sound is rendered), and the wall time. Prints, never fails on a figure.
// Run: `npm run bench:soak` or `node scripts/bench-soak.mjs [minutes]` (about 2 minutes for 30).
// `--worker` (`npm run bench:soak -- --worker`): the analysis Worker's live path instead (tests/e2e/workerSoakRun.ts):
// capture chunks of the same bursts sent to the Worker as fast as it analyses them, with the shipped default model;
// prints the Worker's and the page's heaps after GC every minute of audio, then start / end / max.
import os from 'node:os';
import type { BrowserContext, Page } from 'playwright-core';
import { launchChromium } from '../tests/e2e/browser.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from '../tests/e2e/runtime-server.ts';
import { openRuntimePage } from '../tests/e2e/runtimeTestPage.ts';
import { describeSoak, runStreamingSoak, SOAK_SIGNAL } from '../tests/e2e/streamingSoakRun.ts';
import { describeWorkerSoak, runWorkerSoak } from '../tests/e2e/workerSoakRun.ts';

export function main(minutes = 30): Promise<void> {
  return onRuntimePage(async (browser, page, errors) => {
    console.log(
      `soak benchmark: ${minutes} min of ${SOAK_SIGNAL.pushRateHz} Hz TTS in ${SOAK_SIGNAL.chunkSeconds * 1000} ms chunks, ` +
        `a ${SOAK_SIGNAL.burstSeconds} s burst every ${SOAK_SIGNAL.burstPeriodSeconds} s, energy→jaw fixture model, ` +
        `${SOAK_SIGNAL.contextRateHz} Hz OfflineAudioContext; ${os.cpus().length} cores, load average ${os.loadavg()[0]!.toFixed(2)}`,
    );
    const summary = await runStreamingSoak(browser, page, {
      modelUrl: servedPath(ENERGY_JAW_MODEL),
      totalSeconds: minutes * 60,
      segmentSeconds: 60,
      onSegment: (line) => console.log(`  ${line}`),
    });
    console.log(describeSoak(summary));
    console.log(
      `figures: heap start ${summary.heapStartMB.toFixed(2)} MB, end ${summary.heapEndMB.toFixed(2)} MB, ` +
        `max ${summary.heapMaxMB.toFixed(2)} MB; drift ${(summary.driftMs * 1000).toFixed(2)} µs over ${summary.progress.bursts.length} bursts; ` +
        `wall time ${summary.wallSeconds.toFixed(0)} s; page errors ${errors.length}`,
    );
  });
}

/** Runs `body` on the runtime's test page in a fresh Chromium; closes both after it. */
async function onRuntimePage(
  body: (browser: BrowserContext, page: Page, errors: string[]) => Promise<void>,
): Promise<void> {
  const { server, url } = await startRuntimeServer();
  const { browser, close } = await launchChromium();
  try {
    const page = await openRuntimePage(browser, url);
    const errors: string[] = [];
    page.on('pageerror', (error) => errors.push(String(error)));
    await body(browser, page, errors);
  } finally {
    await close();
    await server.close();
  }
}

export function mainWorker(minutes = 30): Promise<void> {
  return onRuntimePage(async (browser, page, errors) => {
    console.log(
      `worker soak benchmark: ${minutes} min of capture chunks (the default model's rate, one per output frame), ` +
        `a ${SOAK_SIGNAL.burstSeconds} s burst every ${SOAK_SIGNAL.burstPeriodSeconds} s, shipped default model in ` +
        `the analysis Worker; ${os.cpus().length} cores, load average ${os.loadavg()[0]!.toFixed(2)}`,
    );
    const summary = await runWorkerSoak(browser, page, {
      sidecarUrl: '/public/models/default.json',
      totalSeconds: minutes * 60,
      segmentSeconds: 60,
      onSegment: (line) => console.log(`  ${line}`),
    });
    console.log(describeWorkerSoak(summary, false));
    console.log(
      `figures: Worker heap start ${summary.workerHeapStartMB.toFixed(2)} MB, end ${summary.workerHeapEndMB.toFixed(2)} MB, ` +
        `max ${summary.workerHeapMaxMB.toFixed(2)} MB; page heap ${summary.pageHeapStartMB.toFixed(2)} → ` +
        `${summary.pageHeapEndMB.toFixed(2)} MB; wall time ${summary.wallSeconds.toFixed(0)} s; ` +
        `load average ${os.loadavg()[0]!.toFixed(2)}; page errors ${errors.length}`,
    );
  });
}
