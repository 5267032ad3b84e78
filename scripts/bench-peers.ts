// `npm run bench`: speechface beside the other browser lip-sync packages, in one run, in one headless Chromium
// (Debian's, through playwright-core, as the browser tests launch it), on the same clips: GRID s1 test clips
// (tracked lips), LibriSpeech utterances, Festival sentences (exact phone timings). Prints a Markdown table and
// writes bench/results.json (machine, date, versions, every figure). Figures only; it asserts nothing and is no
// part of `npm test`.
//
// Per method (scripts/bench-peers-page.ts says what each one is), one page, the clips played in real time:
// - CPU: user + system time of every process of Chromium's tree (browser, renderer, GPU, audio and other utility
//   processes, all threads), read from /proc/PID/stat before and after the clips play, per second of that window,
//   as % of one core; "own" subtracts the harness (a page that plays the same clips and samples nothing), the mean
//   of its runs first and last.
// - Sound onset → mouth, on the Festival sentences (digital silence, then speech: one unambiguous onset, found by
//   the RMS rule of bench-peers-data.py): per sentence, the first animation frame at or after the onset − 0.1 s
//   whose opening reaches 30 % of the way from its rest (median before the onset) to its speech level (95th
//   percentile after it), minus the onset; median and range. Time is that of what is heard (the context's output
//   timestamp), so a method's own smoothing and look-ahead are in it; the energy envelope shows where "at once" is.
// - Mouth-opening r on the GRID s1 test clips against the tracked lips (−(FAP 4 + 5) of MediaPipe `prepare`), on
//   the video's 25 Hz frames, mean over clips: as shown (lag 0), and at the best lag, which says how late it is.
// - Closure AUC: P(opening at an open vowel's midpoint > at a /p b m/ midpoint), Festival sentences pooled
//   (training's closure.py), as shown and with the method's GRID best lag taken out.
// Then the sizes of the package's assets and the time from page load to the first animated frame
// (scripts/bench-peers-size.ts).
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, readdirSync, readlinkSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import { join } from 'node:path';
import * as prettier from 'prettier';
import { createServer } from 'vite';
import { REPOSITORY_ROOT, chromiumPath, launchChromium } from '../tests/e2e/browser.ts';
import { servedPath } from '../tests/e2e/runtime-server.ts';
import type { BenchClip, MethodName, MouthTrack } from './bench-peers-page.ts';
import { measureSizesAndStart, sizeTable, type SizeReport } from './bench-peers-size.ts';

const CACHE = join(REPOSITORY_ROOT, 'bench/.cache');
const RESULTS = join(REPOSITORY_ROOT, 'bench/results.json');
const PYTHON = join(REPOSITORY_ROOT, 'training/.venv/bin/python');
const GAP_SECONDS = 0.3; // silence sampled after each clip
const CLOCK_TICKS_PER_SECOND = 100; // USER_HZ of /proc/PID/stat on Linux

const METHODS: readonly { name: MethodName; label: string }[] = [
  { name: 'harness', label: 'harness (plays, samples nothing)' },
  { name: 'live', label: 'speechface `live` (live model, live path)' },
  { name: 'paper', label: 'speechface `paper` (2003 method, live path)' },
  { name: 'playback', label: 'speechface `playback` (playback model, bufferSource)' },
  { name: 'energy', label: 'energy envelope (AnalyserNode RMS)' },
  { name: 'wawa', label: 'wawa-lipsync 0.0.2' },
  { name: 'headaudio', label: '@met4citizen/headaudio 0.1.0' },
  { name: 'harness', label: 'harness, again' },
];

interface ManifestClip {
  id: string;
  corpus: 'grid-s1' | 'librispeech' | 'festival';
  wav: string;
  durationSeconds: number;
  onsetSeconds: number;
}

interface Scores {
  mouthOpeningR: number | null;
  mouthOpeningBestR: number | null;
  bestLagSeconds: number | null;
  closureAuc: number | null;
  closureAucAtBestLag: number | null;
  gridClips: number;
  festivalSentences: number;
}

export interface MethodRow {
  name: MethodName;
  label: string;
  cpuPercentOfCore: number;
  ownCpuPercentOfCore: number | null;
  ownCpuRatioToLive: number | null;
  windowSeconds: number;
  onsetToMouthMs: { median: number | null; min: number | null; max: number | null; clips: number };
  scores: Scores | null;
}

/** The pids of every descendant of `root` (not `root` itself), from /proc. */
function descendants(root: number): number[] {
  const children = new Map<number, number[]>();
  for (const entry of readdirSync('/proc')) {
    if (!/^\d+$/.test(entry)) continue;
    try {
      const stat = readFileSync(`/proc/${entry}/stat`, 'utf8');
      const parent = Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]);
      children.set(parent, [...(children.get(parent) ?? []), Number(entry)]);
    } catch {
      // the process ended while we looked
    }
  }
  const found: number[] = [];
  const queue = [...(children.get(root) ?? [])];
  while (queue.length > 0) {
    const pid = queue.shift()!;
    found.push(pid);
    queue.push(...(children.get(pid) ?? []));
  }
  return found;
}

/** Whether `pid` runs Chromium's binary (its browser, renderer, GPU and utility processes all do). */
function isChromium(pid: number): boolean {
  try {
    return /chrom/i.test(readlinkSync(`/proc/${pid}/exe`));
  } catch {
    return false;
  }
}

/** user + system clock ticks of each process (all its threads), by pid. */
function cpuTicks(pids: readonly number[]): Map<number, number> {
  const ticks = new Map<number, number>();
  for (const pid of pids) {
    try {
      const stat = readFileSync(`/proc/${pid}/stat`, 'utf8');
      const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      ticks.set(pid, Number(fields[11]) + Number(fields[12])); // utime, stime: fields 14 and 15 of stat
    } catch {
      // ended
    }
  }
  return ticks;
}

/** CPU seconds the processes alive at both readings spent between them. */
function cpuSecondsBetween(before: Map<number, number>, after: Map<number, number>): number {
  let ticks = 0;
  for (const [pid, value] of after) ticks += value - (before.get(pid) ?? value);
  return ticks / CLOCK_TICKS_PER_SECOND;
}

function quantile(values: readonly number[], fraction: number): number {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.max(0, Math.round((sorted.length - 1) * fraction)))] ?? NaN;
}

/** Onset → mouth latency of one track, s, or null when the mouth never leaves its rest. */
export function onsetToMouthSeconds(track: MouthTrack, onsetSeconds: number): number | null {
  const before = track.opening.filter((_, i) => track.times[i]! < onsetSeconds - 0.1 && track.times[i]! > 0.1);
  const after = track.opening.filter((_, i) => track.times[i]! >= onsetSeconds);
  if (before.length === 0 || after.length === 0) return null;
  const rest = quantile(before, 0.5);
  const speech = quantile(after, 0.95);
  if (!(speech > rest)) return null;
  const threshold = rest + 0.3 * (speech - rest);
  const index = track.times.findIndex((time, i) => time >= onsetSeconds - 0.1 && track.opening[i]! >= threshold);
  return index < 0 ? null : track.times[index]! - onsetSeconds;
}

function run(command: string, args: string[]): void {
  const result = spawnSync(command, args, { cwd: REPOSITORY_ROOT, stdio: 'inherit' });
  if (result.status !== 0) throw new BenchError(`${command} ${args.join(' ')} exited with ${result.status}`);
}

class BenchError extends Error {}

function versions(browserVersion: string): Record<string, string> {
  const version = (name: string): string =>
    (
      JSON.parse(readFileSync(join(REPOSITORY_ROOT, 'node_modules', name, 'package.json'), 'utf8')) as {
        version: string;
      }
    ).version;
  const own = JSON.parse(readFileSync(join(REPOSITORY_ROOT, 'package.json'), 'utf8')) as { version: string };
  const git = (args: string[]): string => execFileSync('git', args, { cwd: REPOSITORY_ROOT, encoding: 'utf8' }).trim();
  return {
    speechface:
      `${own.version} (${git(['rev-parse', '--short', 'HEAD'])}` +
      `${git(['status', '--porcelain', '--untracked-files=no', '--', 'src']) ? ', with uncommitted changes in src/' : ''})`,
    chromium: browserVersion,
    node: process.version,
    'playwright-core': version('playwright-core'),
    vite: version('vite'),
    'onnxruntime-web': version('onnxruntime-web'),
    three: version('three'),
    'wawa-lipsync': version('wawa-lipsync'),
    '@met4citizen/headaudio': version('@met4citizen/headaudio'),
    python: execFileSync(PYTHON, ['--version'], { encoding: 'utf8' }).trim(),
  };
}

const fixed = (value: number | null | undefined, digits: number): string =>
  value === null || value === undefined || !Number.isFinite(value) ? '–' : value.toFixed(digits);

export function methodTable(rows: readonly MethodRow[]): string {
  const lines = [
    '| method | CPU, % of one core (all threads) | own CPU (− harness) | own CPU ÷ `live` | sound onset → mouth, ms (median, range) | mouth-opening r, GRID s1 test (as shown) | r at best lag (lag, ms) | closure AUC (as shown / at best lag) |',
    '| --- | --- | --- | --- | --- | --- | --- | --- |',
  ];
  for (const row of rows) {
    const latency = row.onsetToMouthMs;
    const scores = row.scores;
    lines.push(
      `| ${row.label} | ${fixed(row.cpuPercentOfCore, 1)} | ${fixed(row.ownCpuPercentOfCore, 1)} | ` +
        `${fixed(row.ownCpuRatioToLive, 2)} | ` +
        (latency.median === null
          ? '– | '
          : `${fixed(latency.median, 0)} (${fixed(latency.min, 0)} to ${fixed(latency.max, 0)}) | `) +
        `${fixed(scores?.mouthOpeningR, 3)} | ` +
        (scores?.mouthOpeningBestR == null
          ? '– | '
          : `${fixed(scores.mouthOpeningBestR, 3)} (${fixed((scores.bestLagSeconds ?? NaN) * 1000, 0)}) | `) +
        `${fixed(scores?.closureAuc, 3)} / ${fixed(scores?.closureAucAtBestLag, 3)} |`,
    );
  }
  return lines.join('\n');
}

export async function main(argv: readonly string[]): Promise<number> {
  const quick = argv.includes('--quick');
  try {
    chromiumPath();
    if (!existsSync(PYTHON))
      throw new BenchError(`${PYTHON} is absent: run \`bash scripts/setup-python.sh\` (the bench scores in Python)`);
    mkdirSync(CACHE, { recursive: true });
    const counts = quick ? ['--grid', '2', '--librispeech', '1', '--festival', '2'] : [];
    console.log('bench: preparing the clips (bench/.cache/, git-ignored)');
    const prepared = spawnSync(PYTHON, ['scripts/bench-peers-data.py', 'prepare', '--out', CACHE, ...counts], {
      cwd: REPOSITORY_ROOT,
      stdio: 'inherit',
    });
    if (prepared.status === 2) return 2; // it said which data are missing
    if (prepared.status !== 0) throw new BenchError(`bench-peers-data.py prepare exited with ${prepared.status}`);
    const manifest = JSON.parse(readFileSync(join(CACHE, 'manifest.json'), 'utf8')) as { clips: ManifestClip[] };
    const clips: BenchClip[] = manifest.clips.map((clip) => ({
      id: clip.id,
      url: servedPath(clip.wav),
      durationSeconds: clip.durationSeconds,
    }));
    const audioSeconds = manifest.clips.reduce((sum, clip) => sum + clip.durationSeconds, 0);
    const loadStart = os.loadavg()[0]!;
    console.log(
      `bench: ${clips.length} clips, ${audioSeconds.toFixed(1)} s of audio per method, ${METHODS.length} runs; ` +
        `${os.cpus().length} cores, load average ${loadStart.toFixed(2)}`,
    );

    const server = await createServer({
      configFile: false,
      root: REPOSITORY_ROOT,
      // Its own optimizer cache: the tests' servers over the same root pre-bundle other dependencies.
      cacheDir: join(CACHE, 'vite'),
      logLevel: 'error',
      // No HMR and no file watcher: the repository (training/.venv included) would use up the machine's inotify watches.
      server: { port: 0, host: '127.0.0.1', hmr: false, watch: null, fs: { allow: [REPOSITORY_ROOT] } },
      optimizeDeps: {
        include: ['onnxruntime-web/wasm', 'wawa-lipsync', '@met4citizen/headaudio/modules/headaudio.mjs'],
        entries: ['scripts/bench-peers-page.html'],
      },
    });
    await server.listen();
    const url = server.resolvedUrls?.local[0];
    if (!url) throw new BenchError('the bench server did not report a local URL');
    const series: Record<string, Record<string, MouthTrack>> = {};
    const measured: { name: MethodName; label: string; cpuSeconds: number; windowSeconds: number }[] = [];
    const browserVersion = execFileSync(chromiumPath(), ['--version'], { encoding: 'utf8' }).trim();
    const chromium = await launchChromium();
    try {
      for (const method of METHODS) {
        const page = await chromium.browser.newPage();
        const errors: string[] = [];
        page.on('pageerror', (error) => errors.push(String(error)));
        await page.goto(`${url}scripts/bench-peers-page.html`, { waitUntil: 'domcontentloaded', timeout: 300_000 });
        await page.waitForFunction(() => window.benchReady === true, undefined, { timeout: 300_000 });
        await page.evaluate(({ name, clips }) => window.bench.setUp(name, clips), { name: method.name, clips });
        const pids = descendants(process.pid).filter(isChromium);
        if (pids.length === 0) throw new BenchError('found no Chromium process under this one to measure');
        const before = cpuTicks(pids);
        const started = performance.now();
        const tracks = await page.evaluate((gap) => window.bench.play(gap), GAP_SECONDS);
        const windowSeconds = (performance.now() - started) / 1000;
        const cpuSeconds = cpuSecondsBetween(before, cpuTicks(pids));
        await page.evaluate(() => window.bench.tearDown());
        await page.close();
        if (errors.length > 0) throw new BenchError(`${method.label}: ${errors.join('; ')}`);
        measured.push({ ...method, cpuSeconds, windowSeconds });
        if (method.name !== 'harness')
          series[method.name] = Object.fromEntries(tracks.map((track, i) => [clips[i]!.id, track]));
        console.log(
          `bench: ${method.label}: ${((100 * cpuSeconds) / windowSeconds).toFixed(1)} % of a core over ` +
            `${windowSeconds.toFixed(1)} s`,
        );
      }
    } finally {
      await chromium.close();
      await server.close();
    }

    writeFileSync(join(CACHE, 'series.json'), JSON.stringify(series));
    run(PYTHON, [
      'scripts/bench-peers-data.py',
      'score',
      '--manifest',
      join(CACHE, 'manifest.json'),
      '--series',
      join(CACHE, 'series.json'),
      '--out',
      join(CACHE, 'scores.json'),
    ]);
    const scores = JSON.parse(readFileSync(join(CACHE, 'scores.json'), 'utf8')) as Record<string, Scores>;

    const percent = (m: (typeof measured)[number]): number => (100 * m.cpuSeconds) / m.windowSeconds;
    const harnessRuns = measured.filter((m) => m.name === 'harness').map(percent);
    const harness = harnessRuns.reduce((a, b) => a + b, 0) / harnessRuns.length;
    const liveRun = measured.find((m) => m.name === 'live');
    const liveOwn = liveRun ? percent(liveRun) - harness : NaN;
    const rows: MethodRow[] = measured.map((m) => {
      const own = m.name === 'harness' ? null : percent(m) - harness;
      const latencies =
        m.name === 'harness'
          ? []
          : manifest.clips
              .filter((clip) => clip.corpus === 'festival')
              .map((clip) => onsetToMouthSeconds(series[m.name]![clip.id]!, clip.onsetSeconds))
              .filter((value): value is number => value !== null)
              .map((seconds) => seconds * 1000);
      return {
        name: m.name,
        label: m.label,
        cpuPercentOfCore: percent(m),
        ownCpuPercentOfCore: own,
        ownCpuRatioToLive: own === null ? null : own / liveOwn,
        windowSeconds: m.windowSeconds,
        onsetToMouthMs: {
          median: latencies.length > 0 ? quantile(latencies, 0.5) : null,
          min: latencies.length > 0 ? Math.min(...latencies) : null,
          max: latencies.length > 0 ? Math.max(...latencies) : null,
          clips: latencies.length,
        },
        scores: scores[m.name] ?? null,
      };
    });

    console.log('bench: sizes and start');
    const size: SizeReport = await measureSizesAndStart();
    const loadEnd = os.loadavg()[0]!;
    const results = {
      date: new Date().toISOString(),
      machine: {
        cpu: os.cpus()[0]?.model ?? 'unknown',
        cores: os.cpus().length,
        memoryGiB: Math.round(os.totalmem() / 2 ** 30),
        os: `${os.type()} ${os.release()}`,
        loadAverage1Minute: { start: loadStart, end: loadEnd },
      },
      versions: versions(browserVersion),
      clips: manifest.clips.map(({ id, corpus, durationSeconds, onsetSeconds }) => ({
        id,
        corpus,
        durationSeconds,
        onsetSeconds,
      })),
      quick,
      harnessCpuPercentOfCore: harnessRuns,
      methods: rows,
      size,
    };
    mkdirSync(join(REPOSITORY_ROOT, 'bench'), { recursive: true });
    // Formatted as the repository's Prettier would, so that a run leaves `prettier --check` clean.
    const style = (await prettier.resolveConfig(RESULTS)) ?? {};
    writeFileSync(RESULTS, await prettier.format(JSON.stringify(results), { ...style, parser: 'json' }));
    const date = results.date.slice(0, 16).replace('T', ' ');
    console.log(
      `\n${results.machine.cores} × ${results.machine.cpu}, load average ${loadStart.toFixed(1)} → ` +
        `${loadEnd.toFixed(1)}, ${date} UTC, ${results.versions.chromium} headless, ${clips.length} clips ` +
        `(${audioSeconds.toFixed(0)} s of audio per method)\n`,
    );
    console.log(methodTable(rows));
    console.log(`\n${sizeTable(size)}\n`);
    console.log(`bench: wrote ${RESULTS}`);
    return 0;
  } catch (error) {
    if (error instanceof BenchError || (error instanceof Error && error.message.startsWith('Chromium not found'))) {
      console.error(`bench: ${error.message}`);
      return 1;
    }
    throw error;
  }
}
