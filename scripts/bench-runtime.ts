// Benchmark of the runtime in headless Chromium: the wall-clock figures that depend on the machine's load, which the
// browser tests (tests/e2e/runtime-playback.test.ts, runtime-microphone.test.ts) do not assert. Same recorders, same
// energy→jaw fixture model, same speech WAV between silences. Prints, never fails on a figure.
// Run: `node scripts/bench-runtime.mjs [runs]` (default 3 runs of each; about ten minutes).
//
// - playback sync: when the face reaches the speech onset (the display clock crossing the onset's scheduled play time,
//   interpolated between two render ticks) minus when it is heard (the first tick whose analyser sees the onset
//   rendered, plus the context's outputLatency), ms; one model frame is 40 ms, one render tick ~17 ms.
// - live microphone: `latency.totalSeconds` median and 95th percentile over the run, the algorithmic floor and the
//   processing time per chunk, and the frames delivered per second of page time against the model rate; for the
//   track read in the analysis worker (the default in Chromium), the capture worklet feeding the worker, and the
//   worklet with the analysis on the main thread, runs interleaved, then the median and spread of the runs' medians.
//   `--live` runs only these.
// - live path cost: main-thread ms per second of audio and CPU % of all threads and of the live path's own threads,
//   for the same three paths against a harness, `runs` rounds interleaved (scripts/bench-thread-cost.ts;
//   `--thread-cost` runs only this).
import os from 'node:os';
import { launchChromium } from '../tests/e2e/browser.ts';
import { speechBetweenSilences } from '../tests/e2e/demoFixtures.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from '../tests/e2e/runtime-server.ts';
import { recordMicrophone, recordPlayback, type PlaybackRecord } from '../tests/e2e/runtimeRecorders.ts';
import { formatPushLatency, measurePushLatency } from './bench-push-latency.ts';
import { formatThreadCost, measurePlaybackStart, measureThreadCost } from './bench-thread-cost.ts';

/** Face onset − heard onset, ms, and the mean render tick, ms. */
function playbackSync(record: PlaybackRecord): { errorMs: number; tickMs: number } {
  const onsetTime = record.scheduledStart.when + record.onsetSeconds;
  const ticks = record.ticks;
  const after = ticks.findIndex((tick) => tick.displayTime >= onsetTime);
  const [a, b] = [ticks[after - 1]!, ticks[after]!];
  const faceMs = a.pageMs + ((onsetTime - a.displayTime) / (b.displayTime - a.displayTime)) * (b.pageMs - a.pageMs);
  const rendered = ticks.find((tick) => tick.level > 0.01)!;
  const heardMs = rendered.pageMs + record.outputLatencySeconds * 1000;
  return { errorMs: faceMs - heardMs, tickMs: (ticks[ticks.length - 1]!.pageMs - ticks[0]!.pageMs) / ticks.length };
}

/**
 * The live paths, in the order the runs interleave them: the track read in the worker (SpeechFaceOptions.liveCapture
 * 'auto' in Chromium), the capture worklet feeding the worker ('worklet'), and the worklet with the analysis on the
 * main thread (analysisThread 'main').
 */
const LIVE_PATHS = {
  'worker, track': { analysisThread: 'worker', liveCapture: 'auto' },
  'worker, worklet': { analysisThread: 'worker', liveCapture: 'worklet' },
  main: { analysisThread: 'main', liveCapture: 'worklet' },
} as const;
type LivePath = keyof typeof LIVE_PATHS;
const LIVE_PATH_NAMES = Object.keys(LIVE_PATHS) as LivePath[];

function percentile(sorted: readonly number[], fraction: number): number {
  return sorted[Math.min(sorted.length - 1, Math.floor(sorted.length * fraction))] ?? Number.NaN;
}

export async function main(runs = 3, options: { threadCostOnly?: boolean; liveOnly?: boolean } = {}): Promise<void> {
  if (!options.threadCostOnly) await latencyFigures(runs, options.liveOnly ?? false);
  if (options.liveOnly) return;
  for (const line of formatThreadCost(await measureThreadCost({ rounds: runs }))) console.log(line);
  const start = await measurePlaybackStart();
  const worker = [...start.startMs.worker].sort((a, b) => a - b);
  console.log(
    `bufferSource of a ${start.fileSeconds} s stereo file, connect() to its first sample played: with the worker ` +
      `median ${percentile(worker, 0.5).toFixed(0)} ms (${worker[0]!.toFixed(0)}–${worker[worker.length - 1]!.toFixed(0)} ` +
      `over ${worker.length} connects; ${start.startMs.workerFirst.toFixed(0)} ms at the first connect, the worker ` +
      `started by create()), on the main thread ${start.startMs.main.toFixed(0)} ms (goal ≤ 100; load average ` +
      `${os.loadavg()[0]!.toFixed(2)})`,
  );
  for (const line of formatPushLatency(await measurePushLatency())) console.log(line);
}

async function latencyFigures(runs: number, liveOnly: boolean): Promise<void> {
  const wav = speechBetweenSilences(1.5);
  const modelUrl = servedPath(ENERGY_JAW_MODEL);
  const { server, url } = await startRuntimeServer();
  const load = os.loadavg()[0]!.toFixed(2);
  console.log(`runtime benchmark: ${os.cpus().length} cores, load average ${load}, ${runs} runs each`);
  try {
    const openPage = async (browser: Awaited<ReturnType<typeof launchChromium>>['browser']) => {
      const page = await browser.newPage();
      await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 120_000 });
      await page.waitForFunction(() => window.pageReady === true, undefined, { timeout: 120_000 });
      return page;
    };

    if (!liveOnly) {
      const playback = await launchChromium();
      try {
        const page = await openPage(playback.browser);
        for (let run = 1; run <= runs; run += 1) {
          const record = await recordPlayback(page, modelUrl, servedPath(wav.path));
          const { errorMs, tickMs } = playbackSync(record);
          console.log(
            `playback sync, run ${run}: face onset − heard onset ${errorMs.toFixed(1)} ms ` +
              `(one model frame ${(1000 / record.frameRateHz).toFixed(0)} ms, render tick ${tickMs.toFixed(1)} ms, ` +
              `outputLatency ${(record.outputLatencySeconds * 1000).toFixed(1)} ms)`,
          );
        }
      } finally {
        await playback.close();
      }
    }

    // The live paths interleaved (track, worklet, main, track, …) in one page, so that a change of load hits each.
    const live = await launchChromium({ fakeMicrophoneWav: wav.path });
    const medians = Object.fromEntries(LIVE_PATH_NAMES.map((name) => [name, [] as number[]])) as Record<
      LivePath,
      number[]
    >;
    try {
      const page = await openPage(live.browser);
      for (let run = 1; run <= runs; run += 1)
        for (const path of LIVE_PATH_NAMES) {
          const record = await recordMicrophone(page, modelUrl, wav.totalSeconds * 1.5, LIVE_PATHS[path]);
          const sorted = [...record.latencies].sort((x, y) => x - y);
          const { algorithmicSeconds, processingSeconds } = record.latency;
          const throughput = record.frames.length / (record.recordedSeconds * record.frameRateHz);
          medians[path].push(percentile(sorted, 0.5));
          console.log(
            `live microphone (${path}), run ${run} (${record.contextRateHz} Hz context, load average ` +
              `${os.loadavg()[0]!.toFixed(2)}): total latency median ${percentile(sorted, 0.5)} ms, 95th percentile ` +
              `${percentile(sorted, 0.95)} ms; algorithmic ${(algorithmicSeconds * 1000).toFixed(1)} ms; processing ` +
              `${(processingSeconds * 1000).toFixed(2)} ms per chunk; ${record.frames.length} frames in ` +
              `${record.recordedSeconds.toFixed(2)} s of page time (${(throughput * 100).toFixed(0)} % of the model rate)`,
          );
        }
    } finally {
      await live.close();
    }
    for (const path of LIVE_PATH_NAMES) {
      const sorted = [...medians[path]].sort((x, y) => x - y);
      console.log(
        `live sound-to-mouth (${path}), median of the runs' medians ${percentile(sorted, 0.5)} ms, ` +
          `spread ${sorted[0]}–${sorted[sorted.length - 1]} ms over ${sorted.length} runs (goal ≤ 80)`,
      );
    }
  } finally {
    await server.close();
  }
}
