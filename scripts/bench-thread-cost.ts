// What the live path costs, per thread, in headless Chromium: the fake microphone (a speech WAV in a loop) through
// SpeechFace with the shipped default model and a render loop calling `update`, with features and inference in the
// analysis worker fed by the microphone track read there ('worker-track', the default in Chromium) or by the capture
// worklet ('worker-worklet', `liveCapture: 'worklet'`), or on the main thread ('main', the path before the worker),
// each against a harness page that captures the same microphone and runs the same empty render loop without
// speechface. The modes run interleaved, `rounds` times, one fresh Chromium each, so a change of load hits all.
// Figures only, never a pass/fail: `measureThreadCost()` and `measurePlaybackStart()` return them,
// `node scripts/bench-runtime.mjs --thread-cost` prints them.
//
// - main thread: the page's main-thread task time (DevTools `Performance.getMetrics` TaskDuration, µs resolution),
//   minus the harness's, per second of audio, ms/s;
// - all threads: CPU time (utime + stime, /proc, 10 ms ticks) of the whole Chromium process tree, minus the
//   harness's, as % of one core; and per process type and thread name (the renderer's main thread, the worker, the
//   audio worklet's thread), % of one core.
import { readdirSync, readFileSync } from 'node:fs';
import os from 'node:os';
import type { Page } from 'playwright-core';
import { launchChromium } from '../tests/e2e/browser.ts';
import { speechBetweenSilences } from '../tests/e2e/demoFixtures.ts';
import { servedPath, startRuntimeServer } from '../tests/e2e/runtime-server.ts';

/** The modes in the order each round runs them, and the SpeechFace options of each. */
const MODES = {
  harness: undefined,
  'worker-track': { analysisThread: 'worker', liveCapture: 'auto' },
  'worker-worklet': { analysisThread: 'worker', liveCapture: 'worklet' },
  main: { analysisThread: 'main', liveCapture: 'worklet' },
} as const;
export type ThreadCostMode = keyof typeof MODES;
type SpeechFaceMode = Exclude<ThreadCostMode, 'harness'>;
const SPEECHFACE_MODES = (Object.keys(MODES) as ThreadCostMode[]).filter(
  (mode): mode is SpeechFaceMode => mode !== 'harness',
);

export interface ThreadCostRun {
  mode: ThreadCostMode;
  /** 1-based round, and the 1-minute load average when this run started. */
  round: number;
  loadAverage: number;
  /** Live audio captured during the measurement, s. */
  audioSeconds: number;
  /** Main-thread task time, ms per second of audio (harness included). */
  mainThreadMsPerSecond: number;
  /** CPU of the whole Chromium process tree, % of one core (harness included). */
  totalCpuPercent: number;
  /**
   * CPU per `process type/thread name` of all Chromium processes (`renderer/chromium`: the page's main thread,
   * `renderer/DedicatedWorker`, `renderer/Realtime AudioW`: the audio worklet's), % of one core.
   */
  threads: Record<string, number>;
  /** Model frames delivered per second of audio (25 when the live path keeps up). */
  framesPerSecond: number;
  /** Wake-ups (voluntary context switches: one per sleep) per second, per `process type/thread name`. */
  wakesPerSecond: Record<string, number>;
}

export interface NetThreadCost {
  round: number;
  /** Main-thread task time minus the round's harness, ms per second of audio, and the same by /proc. */
  mainThreadMsPerSecond: number;
  rendererMainCpuMsPerSecond: number;
  /** The whole process tree minus the round's harness, % of one core. */
  totalCpuPercent: number;
  /**
   * The live path's own threads, % of one core, not minus the harness (it has none of them): the analysis Worker
   * (`renderer/DedicatedWorker`) and the capture worklet's audio thread (`renderer/Realtime AudioW`).
   */
  workerCpuPercent: number;
  workletCpuPercent: number;
}

export interface ThreadCostFigures {
  /** 1-minute load average when the measurement started, and the core count. */
  loadAverage: number;
  cores: number;
  runs: ThreadCostRun[];
  /** Per speechface mode, one entry per round. */
  net: Record<SpeechFaceMode, NetThreadCost[]>;
}

const TICKS_PER_SECOND = 100; // USER_HZ on Linux

/** Every process whose ancestry reaches the browser process whose command line holds `token`. */
export function processTree(token: string): number[] {
  const parents = new Map<number, number>();
  let root: number | undefined;
  for (const name of readdirSync('/proc')) {
    const pid = Number(name);
    if (!Number.isInteger(pid)) continue;
    try {
      const stat = readFileSync(`/proc/${pid}/stat`, 'utf8');
      parents.set(pid, Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]));
      if (root === undefined && readFileSync(`/proc/${pid}/cmdline`, 'utf8').includes(token)) {
        const cmdline = readFileSync(`/proc/${pid}/cmdline`, 'utf8');
        if (!cmdline.includes('--type=')) root = pid; // the browser process, not one of its children
      }
    } catch {
      // the process ended meanwhile
    }
  }
  if (root === undefined) return [];
  const tree = [root];
  for (let grew = true; grew;) {
    grew = false;
    for (const [pid, parent] of parents)
      if (tree.includes(parent) && !tree.includes(pid)) {
        tree.push(pid);
        grew = true;
      }
  }
  return tree;
}

/**
 * `value(taskDirectory)` summed per `process type/thread name` over every thread of `pids` (e.g. `renderer/chromium`:
 * a renderer's main thread); a thread that ends meanwhile is left out.
 */
function perThread(
  pids: readonly number[],
  value: (task: string) => { name: string; value: number },
): Map<string, number> {
  const sums = new Map<string, number>();
  for (const pid of pids) {
    let tasks: string[];
    let type: string;
    try {
      tasks = readdirSync(`/proc/${pid}/task`);
      type = /--type=([a-z-]+)/.exec(readFileSync(`/proc/${pid}/cmdline`, 'utf8'))?.[1] ?? 'browser';
    } catch {
      continue;
    }
    for (const tid of tasks) {
      try {
        const { name, value: read } = value(`/proc/${pid}/task/${tid}`);
        const key = `${type}/${name}`;
        sums.set(key, (sums.get(key) ?? 0) + read);
      } catch {
        // the thread ended meanwhile
      }
    }
  }
  return sums;
}

/** CPU ticks (utime + stime) per `process type/thread name`. */
export function threadTicks(pids: readonly number[]): Map<string, number> {
  return perThread(pids, (task) => {
    const stat = readFileSync(`${task}/stat`, 'utf8');
    const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
    return {
      name: stat.slice(stat.indexOf('(') + 1, stat.lastIndexOf(')')),
      value: Number(fields[11]) + Number(fields[12]),
    };
  });
}

/** Voluntary context switches (each a sleep, so a wake-up after it) per `process type/thread name`. */
export function threadWakes(pids: readonly number[]): Map<string, number> {
  return perThread(pids, (task) => {
    const status = readFileSync(`${task}/status`, 'utf8');
    return {
      name: /^Name:\s+(.*)$/m.exec(status)?.[1] ?? '',
      value: Number(/^voluntary_ctxt_switches:\s+(\d+)/m.exec(status)?.[1] ?? 0),
    };
  });
}

/** The page's main-thread task time so far, s, read through one DevTools session kept for the whole run. */
async function mainThreadClock(page: Page): Promise<() => Promise<number>> {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Performance.enable');
  return async () => {
    const { metrics } = await cdp.send('Performance.getMetrics');
    return metrics.find((metric) => metric.name === 'TaskDuration')?.value ?? Number.NaN;
  };
}

export async function measureMode(
  mode: ThreadCostMode,
  serverUrl: string,
  wavPath: string,
  warmUpSeconds: number,
  measureSeconds: number,
  round: number,
): Promise<ThreadCostRun> {
  const loadAverage = os.loadavg()[0]!;
  const token = `--speechface-thread-cost=${process.pid}-${mode}-${Date.now()}`;
  const { browser, close } = await launchChromium({ fakeMicrophoneWav: wavPath, extraArgs: [token] });
  try {
    const page = await browser.newPage();
    await page.goto(`${serverUrl}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 180_000 });
    await page.waitForFunction(() => window.pageReady === true, undefined, { timeout: 180_000 });
    await page.evaluate(async (options) => {
      const state = window as unknown as { benchFrames: number; benchUpdate: (deltaTime: number) => void };
      state.benchFrames = 0;
      if (!options) {
        const context = new AudioContext();
        const stream = await navigator.mediaDevices.getUserMedia({ audio: true });
        const silent = context.createGain();
        silent.gain.value = 0;
        context.createMediaStreamSource(stream).connect(silent).connect(context.destination);
        state.benchUpdate = () => undefined;
      } else {
        const { SpeechFace, microphoneSource } = window.speechface;
        const speech = await SpeechFace.create({ ...options, loadTimeoutSeconds: Infinity });
        speech.on('frame', () => (state.benchFrames += 1));
        await speech.connect(microphoneSource());
        state.benchUpdate = (deltaTime) => speech.update(deltaTime);
      }
      let last = performance.now();
      const tick = (): void => {
        const now = performance.now();
        state.benchUpdate((now - last) / 1000);
        last = now;
        requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    }, MODES[mode]);
    const mainThreadSeconds = await mainThreadClock(page);
    await new Promise((resolve) => setTimeout(resolve, warmUpSeconds * 1000));
    const pids = processTree(token);
    const frames = () => page.evaluate(() => (window as unknown as { benchFrames: number }).benchFrames);
    const [task0, ticks0, frames0, wall0] = [await mainThreadSeconds(), threadTicks(pids), await frames(), Date.now()];
    const wakes0 = threadWakes(pids);
    await new Promise((resolve) => setTimeout(resolve, measureSeconds * 1000));
    const [task1, ticks1, frames1, wall1] = [await mainThreadSeconds(), threadTicks(pids), await frames(), Date.now()];
    const wakesPerSecond: Record<string, number> = {};
    for (const [name, count] of threadWakes(pids))
      wakesPerSecond[name] = (count - (wakes0.get(name) ?? 0)) / ((wall1 - wall0) / 1000);
    const audioSeconds = (wall1 - wall0) / 1000;
    const threads: Record<string, number> = {};
    let total = 0;
    for (const [name, used] of ticks1) {
      const delta = used - (ticks0.get(name) ?? 0);
      total += delta;
      if (delta > 0) threads[name] = (100 * delta) / TICKS_PER_SECOND / audioSeconds;
    }
    return {
      mode,
      round,
      loadAverage,
      audioSeconds,
      mainThreadMsPerSecond: ((task1 - task0) * 1000) / audioSeconds,
      totalCpuPercent: (100 * total) / TICKS_PER_SECOND / audioSeconds,
      threads,
      framesPerSecond: (frames1 - frames0) / audioSeconds,
      wakesPerSecond,
    };
  } finally {
    await close();
  }
}

/**
 * Measures the harness and each live path, one fresh Chromium each, `measureSeconds` of live audio after
 * `warmUpSeconds`, all of them `rounds` times in turn.
 */
export async function measureThreadCost(
  options: { warmUpSeconds?: number; measureSeconds?: number; rounds?: number } = {},
): Promise<ThreadCostFigures> {
  const { warmUpSeconds = 4, measureSeconds = 20, rounds = 2 } = options;
  const wav = speechBetweenSilences(1.5);
  const loadAverage = os.loadavg()[0]!;
  const { server, url } = await startRuntimeServer();
  try {
    const runs: ThreadCostRun[] = [];
    for (let round = 1; round <= rounds; round += 1)
      for (const mode of Object.keys(MODES) as ThreadCostMode[])
        runs.push(await measureMode(mode, url, wav.path, warmUpSeconds, measureSeconds, round));
    const net = (mode: SpeechFaceMode): NetThreadCost[] =>
      runs
        .filter((run) => run.mode === mode)
        .map((run) => {
          const harness = runs.find((item) => item.mode === 'harness' && item.round === run.round)!;
          const rendererMain = (item: ThreadCostRun): number => item.threads['renderer/chromium'] ?? 0;
          return {
            round: run.round,
            mainThreadMsPerSecond: run.mainThreadMsPerSecond - harness.mainThreadMsPerSecond,
            rendererMainCpuMsPerSecond: (rendererMain(run) - rendererMain(harness)) * 10,
            totalCpuPercent: run.totalCpuPercent - harness.totalCpuPercent,
            workerCpuPercent: run.threads['renderer/DedicatedWorker'] ?? 0,
            workletCpuPercent: run.threads['renderer/Realtime AudioW'] ?? 0,
          };
        });
    const byMode = Object.fromEntries(SPEECHFACE_MODES.map((mode) => [mode, net(mode)]));
    return { loadAverage, cores: os.cpus().length, runs, net: byMode as ThreadCostFigures['net'] };
  } finally {
    await server.close();
  }
}

/** The figures as lines of text. */
export function formatThreadCost(figures: ThreadCostFigures): string[] {
  const lines = [
    `live path cost (fake microphone, shipped default model, headless Chromium; ${figures.cores} cores, ` +
      `load average ${figures.loadAverage.toFixed(2)} at the start):`,
  ];
  for (const run of figures.runs) {
    const threads = Object.entries(run.threads)
      .sort((a, b) => b[1] - a[1])
      .slice(0, 8)
      .map(([name, percent]) => `${name} ${percent.toFixed(1)}`)
      .join(', ');
    lines.push(
      `  round ${run.round} ${run.mode} (load ${run.loadAverage.toFixed(2)}): main thread ${run.mainThreadMsPerSecond.toFixed(2)} ms/s, all threads ` +
        `${run.totalCpuPercent.toFixed(1)} % of a core, ${run.framesPerSecond.toFixed(1)} frames/s over ` +
        `${run.audioSeconds.toFixed(1)} s (busiest threads, %: ${threads})`,
    );
  }
  for (const mode of SPEECHFACE_MODES)
    for (const net of figures.net[mode])
      lines.push(
        `  round ${net.round} ${mode} − harness: main thread ${net.mainThreadMsPerSecond.toFixed(2)} ms of tasks per ` +
          `second of audio (${net.rendererMainCpuMsPerSecond.toFixed(1)} ms of CPU by /proc; goal ≤ 0.2), all threads ` +
          `${net.totalCpuPercent.toFixed(1)} % of one core (goal ≤ 1); the Worker ${net.workerCpuPercent.toFixed(1)} %, ` +
          `the worklet's audio thread ${net.workletCpuPercent.toFixed(1)} %`,
      );
  return lines;
}

export interface PlaybackStartFigures {
  /** Length of the file played (stereo, at the context's rate), s. */
  fileSeconds: number;
  /**
   * From calling `connect(bufferSource(file))` to its first sample's scheduled play time, ms: on the main thread, with
   * the worker at the first connect (which starts the worker), and at each of the `WORKER_CONNECTS` connects after it.
   */
  startMs: { main: number; workerFirst: number; worker: number[] };
}

/** Connects of the worker path after the first, each disconnected after a pause (their start varies with load). */
const WORKER_CONNECTS = 5;

/**
 * How long a long file (the speech WAV repeated to `fileSeconds` in both channels of an AudioBuffer) takes to start
 * playing after `connect()`, with the analysis worker and on the main thread, in one headless Chromium.
 */
export async function measurePlaybackStart(fileSeconds = 300): Promise<PlaybackStartFigures> {
  const wav = speechBetweenSilences(0.5);
  const { server, url } = await startRuntimeServer();
  const { browser, close } = await launchChromium();
  try {
    const page = await browser.newPage();
    await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 180_000 });
    await page.waitForFunction(() => window.pageReady === true, undefined, { timeout: 180_000 });
    const startMs = await page.evaluate(
      async ({ wavUrl, fileSeconds, workerConnects }) => {
        const { SpeechFace, bufferSource } = window.speechface;
        const result = { main: NaN, workerFirst: NaN, worker: [] as number[] };
        for (const analysisThread of ['worker', 'main'] as const) {
          const speech = await SpeechFace.create({ analysisThread, loadTimeoutSeconds: Infinity });
          const context = speech.context;
          const clip = await context.decodeAudioData(await (await fetch(wavUrl)).arrayBuffer());
          const file = context.createBuffer(2, Math.round(fileSeconds * context.sampleRate), context.sampleRate);
          const source = clip.getChannelData(0);
          for (let channel = 0; channel < 2; channel += 1) {
            const samples = file.getChannelData(channel);
            for (let offset = 0; offset < samples.length; offset += source.length)
              samples.set(source.subarray(0, Math.min(source.length, samples.length - offset)), offset);
          }
          const connects = analysisThread === 'worker' ? 1 + workerConnects : 1;
          for (let n = 0; n < connects; n += 1) {
            const before = window.scheduledStarts.length;
            const calledAt = context.currentTime;
            await speech.connect(bufferSource(file));
            const ms = ((window.scheduledStarts[before]?.when ?? NaN) - calledAt) * 1000;
            if (analysisThread === 'main') result.main = ms;
            else if (n === 0) result.workerFirst = ms;
            else result.worker.push(ms);
            await new Promise((resolve) => setTimeout(resolve, 1500));
            await speech.disconnect();
          }
          await speech.dispose();
        }
        return result;
      },
      { wavUrl: servedPath(wav.path), fileSeconds, workerConnects: WORKER_CONNECTS },
    );
    return { fileSeconds, startMs };
  } finally {
    await close();
    await server.close();
  }
}
