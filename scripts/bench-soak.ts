// Soak benchmark in headless Chromium: 30 minutes (by default) of TTS streamed through a pushSource, driven faster
// than real time by an OfflineAudioContext, with `update` called at every 100 ms step — the same driver as the
// browser test tests/e2e/runtime-soak.test.ts, which runs 3 minutes of it. Prints the JavaScript heap after a full
// garbage collection (read through the DevTools protocol) every minute of audio, then: heap start (after the first
// minute) / end / max, the drift of the face against the sound over the run (per burst: when the jaw crosses half
// open minus when the burst's sound is rendered), and the wall time. Prints, never fails on a figure.
// Run: `npm run bench:soak` or `node scripts/bench-soak.mjs [minutes]` (about 2 minutes for 30).
import os from 'node:os';
import { launchChromium } from '../tests/e2e/browser.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from '../tests/e2e/runtime-server.ts';
import { openRuntimePage } from '../tests/e2e/runtimeTestPage.ts';
import { describeSoak, runStreamingSoak, SOAK_SIGNAL } from '../tests/e2e/streamingSoakRun.ts';

export async function main(minutes = 30): Promise<void> {
  const { server, url } = await startRuntimeServer();
  const { browser, close } = await launchChromium();
  try {
    const page = await openRuntimePage(browser, url);
    const errors: string[] = [];
    page.on('pageerror', (error) => errors.push(String(error)));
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
  } finally {
    await close();
    await server.close();
  }
}
