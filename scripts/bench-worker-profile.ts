// Where the analysis Worker's CPU goes during a live capture in headless Chromium: a V8 CPU profile of the Worker
// (DevTools Profiler domain on the worker's target, through puppeteer-core), taken over `measureSeconds` of the fake
// microphone after a warm-up, beside the Worker thread's CPU by /proc over the same interval. The profile's self time
// is grouped by stage (the module a function is in, or the Chromium built-in it is), and the inclusive time of the
// live path's entry points is given too. Figures only, never a pass/fail;
// `node scripts/bench-runtime.mjs --worker-profile [rounds] [--worklet]` prints them (docs/benchmarks.md).
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readdirSync, readFileSync } from 'node:fs';
import os from 'node:os';
import { join } from 'node:path';
import puppeteer, { type CDPSession } from 'puppeteer-core';
import { chromiumPath } from '../tests/e2e/browser.ts';
import { speechBetweenSilences } from '../tests/e2e/demoFixtures.ts';
import { startRuntimeServer } from '../tests/e2e/runtime-server.ts';
import { processTree, threadTicks } from './bench-thread-cost.ts';

interface ProfileNode {
  id: number;
  callFrame: { functionName: string; url: string; lineNumber: number };
  children?: number[];
  positionTicks?: { line: number; ticks: number }[];
}
interface Profile {
  nodes: ProfileNode[];
  samples: number[];
  timeDeltas: number[];
  startTime: number;
  endTime: number;
}

/** The stage a profile node's own time counts for: by module path, or by the built-in's name. */
function stageOf(frame: ProfileNode['callFrame']): string {
  const { url, functionName: name } = frame;
  if (name === '(idle)' || name === '(program)' || name === '(garbage collector)' || name === '(root)') return name;
  if (url.endsWith('.wasm') || /^(wasm-function|\$)/.test(name) || url.startsWith('wasm://')) return 'onnxruntime wasm';
  if (url.includes('onnxruntime')) return 'onnxruntime JS';
  const stages: [RegExp, string][] = [
    [/\/src\/features\/normalization/, 'normalisation'],
    [/\/src\/features\//, 'features'],
    [/\/src\/audio\/resample\//, 'resampler'],
    [/\/src\/audio\/speechActivity/, 'speech activity'],
    [/\/src\/sources\/trackFrameCapture/, 'track reading (mix, clip, chunk)'],
    [/\/src\/inference\/(featureSequence|contextWindows)/, 'windows / sequence input'],
    [/\/src\/inference\/(smoothing|decode)/, 'decode + smoothing'],
    [/\/src\/inference\/loadModel/, 'inference call (ours)'],
    [/\/src\/inference\/fapStream/, 'FAP stream'],
    [/\/src\/inference\//, 'inference (other of ours)'],
    [/\/src\/sources\//, 'worker message handling'],
    [/\/src\//, 'other of ours'],
  ];
  for (const [pattern, stage] of stages) if (pattern.test(url)) return stage;
  if (url === '') return `built-in ${name || '(anonymous)'}`;
  return `other JS (${url.replace(/^.*\//, '')})`;
}

/** Self time per stage and inclusive time per named function of ours, ms, from one profile. */
function summarise(profile: Profile): {
  self: Map<string, number>;
  selfByFunction: Map<string, number>;
  inclusive: Map<string, number>;
  totalMs: number;
} {
  const byId = new Map(profile.nodes.map((node) => [node.id, node]));
  const parent = new Map<number, number>();
  for (const node of profile.nodes) for (const child of node.children ?? []) parent.set(child, node.id);
  const self = new Map<string, number>();
  const inclusive = new Map<string, number>();
  const selfByFunction = new Map<string, number>();
  let totalMs = 0;
  for (let k = 0; k < profile.samples.length; k += 1) {
    // timeDeltas[k] is the time before sample k; the sample stands for the interval after it (the next delta).
    const ms = (profile.timeDeltas[k + 1] ?? profile.timeDeltas[k] ?? 0) / 1000;
    const node = byId.get(profile.samples[k]!)!;
    totalMs += ms;
    const stage = stageOf(node.callFrame);
    self.set(stage, (self.get(stage) ?? 0) + ms);
    const own = `${node.callFrame.functionName} (${functionPlace(node.callFrame)})`;
    selfByFunction.set(own, (selfByFunction.get(own) ?? 0) + ms);
    const seen = new Set<string>();
    for (let id: number | undefined = node.id; id !== undefined; id = parent.get(id)) {
      const { functionName, url } = byId.get(id)!.callFrame;
      if (!functionName || functionName.startsWith('(')) continue;
      const key = `${functionName} (${functionPlace(byId.get(id)!.callFrame)})`;
      if (seen.has(key)) continue;
      seen.add(key);
      inclusive.set(key, (inclusive.get(key) ?? 0) + ms);
    }
  }
  return { self, selfByFunction, inclusive, totalMs };
}

/** A function's file and line (1-based), or 'built-in'. */
function functionPlace(frame: ProfileNode['callFrame']): string {
  const file = frame.url.replace(/^.*\//, '').replace(/\?.*$/, '');
  return file ? `${file}:${frame.lineNumber + 1}` : 'built-in';
}

const TICKS_PER_SECOND = 100;

/** perf's sampling rate on the Worker thread, Hz (CPU time: a descheduled thread is not sampled). */
const PERF_HZ = 2000;

/** The V8 profiler's sampling interval, µs. */
const V8_SAMPLING_US = 250;

/** The stage of the innermost JS frame of each `perf script` sample (ms of CPU each), and its leaf's stage/symbol. */
function perfStages(script: string): {
  byStage: Map<string, number>;
  byLeaf: Map<string, number>;
  byNative: Map<string, number>;
} {
  const ms = 1000 / PERF_HZ;
  const byStage = new Map<string, number>();
  const byLeaf = new Map<string, number>();
  const byNative = new Map<string, number>();
  const add = (map: Map<string, number>, key: string): void => void map.set(key, (map.get(key) ?? 0) + ms);
  for (const sample of script.split(/\n\s*\n/)) {
    const frames = sample
      .split('\n')
      .map((line) => line.trim())
      .filter((line) => line.length > 0);
    if (frames.length === 0) continue;
    const parsed = frames.map((line) => {
      const match = /^[0-9a-f]+ (.*) \(([^)]*)\)$/.exec(line);
      return { symbol: match?.[1] ?? line, dso: match?.[2] ?? '' };
    });
    const js = parsed.find(({ dso }) => dso.includes('perf-') && dso.endsWith('.map'));
    const leaf = parsed[0]!;
    const leafKind = leaf.dso.includes('perf-')
      ? 'JS'
      : leaf.dso.includes('kernel')
        ? 'kernel'
        : leaf.dso.replace(/^.*\//, '');
    let stage: string;
    if (!js) stage = `outside JS (${leafKind === 'chromium' ? 'Chromium' : leafKind})`;
    else {
      const url = /(https?:\/\/\S+)/.exec(js.symbol)?.[1] ?? '';
      const name = js.symbol.replace(/^JS:[*~^+']*/, '').split(' ')[0] ?? '';
      stage = stageOf({ functionName: name, url: url.replace(/:\d+:\d+$/, ''), lineNumber: 0 });
      if (/^JS:wasm-function|^Stub:(js-to-wasm|wasm-to-js)/.test(js.symbol)) stage = 'onnxruntime wasm';
      if (leafKind !== 'JS') {
        stage += ' (native under it)';
        add(
          byNative,
          `${js.symbol.replace(/http:\/\/[^/]+\//, '').replace(/\?[^:]*/, '')} → ${leafKind} ${leaf.symbol === '[unknown]' ? '' : leaf.symbol}`,
        );
      }
    }
    add(byStage, stage);
    add(
      byLeaf,
      leafKind === 'JS'
        ? leaf.symbol.replace(/http:\/\/[^/]+\//, '')
        : `${leafKind} ${leaf.symbol === '[unknown]' ? '' : leaf.symbol}`,
    );
  }
  return { byStage, byLeaf, byNative };
}

/** The `top` largest entries of `map` (ms in `seconds`) as ms per second. */
function perSecondOf(map: Map<string, number>, top: number, seconds: number): Record<string, number> {
  return Object.fromEntries(
    [...map]
      .sort((a, b) => b[1] - a[1])
      .slice(0, top)
      .map(([key, ms]) => [key, ms / seconds]),
  );
}

/** CPU ticks (/proc) of the Worker threads (`renderer/DedicatedWorker`) under the browser launched with `token`. */
function workerTicks(token: string): number {
  return threadTicks(processTree(token)).get('renderer/DedicatedWorker') ?? 0;
}

/** Thread ids of the Worker threads under the browser launched with `token`. */
function workerTids(token: string): string[] {
  const tids: string[] = [];
  for (const pid of processTree(token))
    for (const tid of readdirSync(`/proc/${pid}/task`))
      try {
        if (readFileSync(`/proc/${pid}/task/${tid}/comm`, 'utf8').startsWith('DedicatedWorker')) tids.push(tid);
      } catch {
        // ended
      }
  return tids;
}

/** Voluntary context switches (one per sleep, so one per wake) of the Worker threads so far. */
function workerSwitches(token: string): number {
  let switches = 0;
  for (const pid of processTree(token))
    for (const tid of readdirSync(`/proc/${pid}/task`))
      try {
        const status = readFileSync(`/proc/${pid}/task/${tid}/status`, 'utf8');
        if (!/^Name:\s+DedicatedWorker/m.test(status)) continue;
        switches += Number(/^voluntary_ctxt_switches:\s+(\d+)/m.exec(status)?.[1] ?? 0);
      } catch {
        // ended
      }
  return switches;
}

export interface WorkerProfileRun {
  round: number;
  loadAverage: number;
  measureSeconds: number;
  /** The Worker thread's CPU by /proc over the profiled interval, % of one core, and its wake-ups per second. */
  workerCpuPercent: number;
  workerWakesPerSecond: number;
  /** Self time per stage, ms per second of audio (the profile's samples, idle included). */
  selfMsPerSecond: Record<string, number>;
  /** Self time of the busiest functions, ms per second of audio. */
  selfByFunctionMsPerSecond: Record<string, number>;
  /** Inclusive time of the busiest named functions, ms per second of audio. */
  inclusiveMsPerSecond: Record<string, number>;
}

/**
 * Profiles the analysis Worker of a live microphone capture (`liveCapture` 'auto': the track read in the Worker;
 * 'worklet': the capture worklet feeding it), one fresh Chromium per round.
 */
export async function profileWorker(
  options: {
    rounds?: number;
    warmUpSeconds?: number;
    measureSeconds?: number;
    liveCapture?: 'auto' | 'worklet';
    /** 'v8': DevTools' sampling profiler (wall time); 'perf': Linux perf (CPU time); 'none': /proc only. */
    profiler?: 'v8' | 'perf' | 'none';
  } = {},
): Promise<WorkerProfileRun[]> {
  const { rounds = 1, warmUpSeconds = 4, measureSeconds = 20, liveCapture = 'auto', profiler = 'perf' } = options;
  const wav = speechBetweenSilences(1.5);
  const { server, url } = await startRuntimeServer();
  const runs: WorkerProfileRun[] = [];
  try {
    for (let round = 1; round <= rounds; round += 1) {
      const token = `--speechface-worker-profile=${process.pid}-${round}-${Date.now()}`;
      const browser = await puppeteer.launch({
        executablePath: chromiumPath(),
        headless: true,
        userDataDir: mkdtempSync(join(os.tmpdir(), 'speechface-chromium-')),
        args: [
          '--no-sandbox',
          '--disable-gpu',
          '--no-first-run',
          '--disable-background-networking',
          '--disable-component-update',
          '--autoplay-policy=no-user-gesture-required',
          '--use-fake-ui-for-media-stream',
          '--use-fake-device-for-media-stream',
          `--use-file-for-fake-audio-capture=${wav.path}`,
          token,
          ...(profiler === 'perf'
            ? [
                '--js-flags=--perf-basic-prof --interpreted-frames-native-stack --logfile=/dev/null --no-logfile-per-isolate',
              ]
            : []),
        ],
      });
      try {
        const page = await browser.newPage();
        const workers: CDPSession[] = [];
        page.on('workercreated', (worker) => workers.push(worker.client));
        await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 180_000 });
        await page.waitForFunction(() => window.pageReady === true, { timeout: 180_000 });
        await page.evaluate(async (liveCapture) => {
          const { SpeechFace, microphoneSource } = window.speechface;
          const speech = await SpeechFace.create({
            analysisThread: 'worker',
            liveCapture,
            loadTimeoutSeconds: Infinity,
          });
          await speech.connect(microphoneSource());
          void window.renderUntil(speech, () => false); // update() at every animation frame, for ever
        }, liveCapture);
        await new Promise((resolve) => setTimeout(resolve, warmUpSeconds * 1000));
        if (workers.length !== 1) throw new Error(`expected one worker, the page has ${workers.length}`);
        const worker = workers[0]!;
        const loadAverage = os.loadavg()[0]!;
        const [wall0, ticks0, wakes0] = [Date.now(), workerTicks(token), workerSwitches(token)];
        const measured = (): Pick<WorkerProfileRun, 'measureSeconds' | 'workerCpuPercent' | 'workerWakesPerSecond'> => {
          const seconds = (Date.now() - wall0) / 1000;
          return {
            measureSeconds: seconds,
            workerCpuPercent: (100 * (workerTicks(token) - ticks0)) / TICKS_PER_SECOND / seconds,
            workerWakesPerSecond: (workerSwitches(token) - wakes0) / seconds,
          };
        };
        const none = { selfMsPerSecond: {}, selfByFunctionMsPerSecond: {}, inclusiveMsPerSecond: {} };
        if (profiler === 'none') {
          await new Promise((resolve) => setTimeout(resolve, measureSeconds * 1000));
          runs.push({ round, loadAverage, ...measured(), ...none });
          continue;
        }
        if (profiler === 'perf') {
          const data = join(mkdtempSync(join(os.tmpdir(), 'speechface-perf-')), 'worker.data');
          const record = ['record', '-q', '-F', String(PERF_HZ), '-g', '-o', data, '-t', workerTids(token).join(',')];
          execFileSync('perf', [...record, '--', 'sleep', String(measureSeconds)], { stdio: 'ignore' });
          const cost = measured();
          const script = execFileSync('perf', ['script', '-i', data, '-F', 'ip,sym,dso'], {
            maxBuffer: 1 << 30,
            encoding: 'utf8',
            stdio: ['ignore', 'pipe', 'ignore'],
          });
          const { byStage, byLeaf, byNative } = perfStages(script);
          runs.push({
            round,
            loadAverage,
            ...cost,
            selfMsPerSecond: perSecondOf(byStage, 40, cost.measureSeconds),
            selfByFunctionMsPerSecond: perSecondOf(byLeaf, 30, cost.measureSeconds),
            inclusiveMsPerSecond: perSecondOf(byNative, 30, cost.measureSeconds),
          });
          continue;
        }
        await worker.send('Profiler.enable');
        await worker.send('Profiler.setSamplingInterval', { interval: V8_SAMPLING_US });
        await worker.send('Profiler.start');
        await new Promise((resolve) => setTimeout(resolve, measureSeconds * 1000));
        const { profile } = (await worker.send('Profiler.stop')) as unknown as { profile: Profile };
        const cost = measured();
        const { self, selfByFunction, inclusive } = summarise(profile);
        runs.push({
          round,
          loadAverage,
          ...cost,
          selfMsPerSecond: perSecondOf(self, 40, cost.measureSeconds),
          selfByFunctionMsPerSecond: perSecondOf(selfByFunction, 40, cost.measureSeconds),
          inclusiveMsPerSecond: perSecondOf(inclusive, 40, cost.measureSeconds),
        });
      } finally {
        await browser.close();
      }
    }
  } finally {
    await server.close();
  }
  return runs;
}

/** The runs as lines of text. */
export function formatWorkerProfile(runs: readonly WorkerProfileRun[]): string[] {
  const lines: string[] = [];
  for (const run of runs) {
    lines.push(
      `worker profile, round ${run.round} (load ${run.loadAverage.toFixed(2)}, ${run.measureSeconds.toFixed(1)} s): ` +
        `the Worker thread ${run.workerCpuPercent.toFixed(2)} % of one core by /proc, ` +
        `${run.workerWakesPerSecond.toFixed(1)} wake-ups a second`,
    );
    lines.push('  self time, ms per second of audio:');
    for (const [stage, ms] of Object.entries(run.selfMsPerSecond))
      lines.push(`    ${ms.toFixed(3).padStart(8)}  ${stage}`);
    lines.push('  self time by function, ms per second of audio:');
    for (const [name, ms] of Object.entries(run.selfByFunctionMsPerSecond))
      lines.push(`    ${ms.toFixed(3).padStart(8)}  ${name}`);
    lines.push('  inclusive time, ms per second of audio:');
    for (const [name, ms] of Object.entries(run.inclusiveMsPerSecond))
      lines.push(`    ${ms.toFixed(3).padStart(8)}  ${name}`);
  }
  return lines;
}
