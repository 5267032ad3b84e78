// Benchmark of the offline CLI as a user installs it: `speechface analyze` from the packed package's files (dist/ and
// bin/, no src/) in a fresh folder, on long files built from the committed samples (public/samples/*.wav, repeated;
// no network). Prints, per input, the real-time factor (audio seconds per wall second, and per CPU second: the machine
// is shared), the CLI process's peak RSS, and the start-up: the whole run on a 4 s clip (GRID bbaf3s), `--version` (module loading
// alone), and Node's own start. Prints, never fails on a figure.
//
//   node scripts/bench-offline.mjs [minutes,...] [--package DIR] [--model SIDECAR] [--runs N]
//
// minutes: default 10,60. --package: a source checkout to benchmark (default this one; `npm run build` runs there
// first when its dist/ lacks cli.js). Import `benchOffline` and `formatOfflineReport` to call it from another script.
import { execFileSync, spawnSync } from 'node:child_process';
import {
  cpSync,
  existsSync,
  mkdirSync,
  mkdtempSync,
  readFileSync,
  rmSync,
  statSync,
  symlinkSync,
  writeFileSync,
} from 'node:fs';
import os from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
const SAMPLES = join(ROOT, 'public/samples');
const STARTUP_CLIP = join(ROOT, 'public/samples/grid-bbaf3s.wav'); // 4.0 s, 16 kHz mono 16-bit

/** Printed by the CLI's process as it exits (preloaded with --import): its peak RSS (KiB) and CPU time (µs). */
const REPORT_USAGE =
  'data:text/javascript,process.on("exit",()=>{const u=process.resourceUsage();' +
  'process.stderr.write("bench-usage "+u.maxRSS+" "+(u.userCPUTime+u.systemCPUTime)+"\\n")})';

/** The 16-bit PCM samples and rate of a canonical 44-byte-header mono WAV. */
function readPcm16(path) {
  const bytes = readFileSync(path);
  let offset = 12;
  let rateHz = 0;
  while (offset + 8 <= bytes.length) {
    const id = bytes.toString('ascii', offset, offset + 4);
    const size = bytes.readUInt32LE(offset + 4);
    if (id === 'fmt ') {
      if (bytes.readUInt16LE(offset + 8) !== 1 || bytes.readUInt16LE(offset + 10) !== 1)
        throw new Error(`${path}: not 16-bit PCM mono`);
      rateHz = bytes.readUInt32LE(offset + 12);
    }
    if (id === 'data') return { rateHz, pcm: bytes.subarray(offset + 8, offset + 8 + size) };
    offset += 8 + size + (size % 2);
  }
  throw new Error(`${path}: no data chunk`);
}

/** The 44-byte header of a 16-bit mono PCM WAV of `frames` samples at `rateHz`. */
export function pcm16WavHeader(frames, rateHz) {
  const header = Buffer.alloc(44);
  header.write('RIFF', 0);
  header.writeUInt32LE(36 + frames * 2, 4);
  header.write('WAVEfmt ', 8);
  header.writeUInt32LE(16, 16);
  header.writeUInt16LE(1, 20);
  header.writeUInt16LE(1, 22);
  header.writeUInt32LE(rateHz, 24);
  header.writeUInt32LE(rateHz * 2, 28);
  header.writeUInt16LE(2, 32);
  header.writeUInt16LE(16, 34);
  header.write('data', 36);
  header.writeUInt32LE(frames * 2, 40);
  return header;
}

/** Writes `minutes` of audio: the committed 16 kHz samples one after another, repeated, as a 16-bit mono WAV. */
export function writeSampleWav(path, minutes) {
  const clips = ['espeak-en-us', 'grid-bbaf3s', 'espeak-de', 'grid-bbas2p', 'espeak-fr-f', 'espeak-cmn', 'espeak-es']
    .map((name) => readPcm16(join(SAMPLES, `${name}.wav`)))
    .filter((clip) => clip.rateHz === 16000);
  const rateHz = 16000;
  const totalBytes = Math.round(minutes * 60 * rateHz) * 2;
  const parts = [pcm16WavHeader(totalBytes / 2, rateHz)];
  let written = 0;
  for (let k = 0; written < totalBytes; k += 1) {
    const pcm = clips[k % clips.length].pcm;
    const piece = pcm.subarray(0, Math.min(pcm.length, totalBytes - written));
    parts.push(piece);
    written += piece.length;
  }
  writeFileSync(path, Buffer.concat(parts));
  return { seconds: totalBytes / 2 / rateHz, bytes: 44 + totalBytes };
}

/**
 * The package as `npm install` lays it out (package.json, dist/, bin/; onnxruntime-web beside it), in `folder`:
 * returns the path of its bin/speechface.mjs, which finds no src/ and runs dist/cli.js.
 */
export function installPackage(packageDir, folder) {
  if (!existsSync(join(packageDir, 'dist/cli.js')))
    execFileSync(process.execPath, [join(packageDir, 'scripts/build.mjs')], { cwd: packageDir, stdio: 'inherit' });
  const installed = join(folder, 'node_modules/speechface');
  mkdirSync(installed, { recursive: true });
  for (const item of ['package.json', 'dist', 'bin'])
    cpSync(join(packageDir, item), join(installed, item), { recursive: true });
  // Its peer dependencies, as a user's app has them (README: npm install speechface three onnxruntime-web).
  const { peerDependencies = {} } = JSON.parse(readFileSync(join(packageDir, 'package.json'), 'utf8'));
  for (const name of Object.keys(peerDependencies)) {
    const source = join(packageDir, 'node_modules', name);
    if (!existsSync(source)) continue; // an optional peer this checkout lacks
    mkdirSync(dirname(join(folder, 'node_modules', name)), { recursive: true });
    symlinkSync(source, join(folder, 'node_modules', name), 'dir');
  }
  return join(installed, 'bin/speechface.mjs');
}

/** Runs `node [--import usage] args` once; wall seconds, CPU seconds and peak RSS (MiB) of that process. */
function measure(args, { usage = true } = {}) {
  const started = performance.now();
  const child = spawnSync(process.execPath, usage ? ['--import', REPORT_USAGE, ...args] : args, { encoding: 'utf8' });
  const wallSeconds = (performance.now() - started) / 1000;
  if (child.status !== 0) throw new Error(`node ${args.join(' ')} failed (${child.status}): ${child.stderr}`);
  const match = /bench-usage (\d+) (\d+)/.exec(child.stderr ?? '');
  return {
    wallSeconds,
    cpuSeconds: match ? Number(match[2]) / 1e6 : Number.NaN,
    peakRssMiB: match ? Number(match[1]) / 1024 : Number.NaN,
  };
}

/** Median of `runs` runs by wall time (the whole record of that run). */
function medianRun(runs, body) {
  const records = Array.from({ length: runs }, body).sort((a, b) => a.wallSeconds - b.wallSeconds);
  return records[Math.floor(records.length / 2)];
}

/**
 * Runs the benchmark; returns its figures: `{ machine, startup: { node, version, clip }, files: [...] }`, each run
 * `{ wallSeconds, cpuSeconds, peakRssMiB }`, each file also `{ minutes, audioSeconds, realTime, realTimeCpu }`.
 */
export async function benchOffline({ minutes = [10, 60], packageDir = ROOT, model, runs = 3 } = {}) {
  const folder = mkdtempSync(join(os.tmpdir(), 'speechface-bench-offline-'));
  try {
    const cli = installPackage(resolve(packageDir), join(folder, 'app'));
    const modelArgs = model ? ['--model', resolve(model)] : [];
    const analyze = (input) => [cli, 'analyze', input, ...modelArgs, '--out', join(folder, 'out.csv')];
    const startup = {
      node: medianRun(runs, () => measure(['-e', '0'], { usage: false })),
      version: medianRun(runs, () => measure([cli, '--version'])),
      clip: medianRun(runs, () => measure(analyze(STARTUP_CLIP))),
      clipSeconds: readPcm16(STARTUP_CLIP).pcm.length / 2 / 16000,
    };
    const files = [];
    for (const length of minutes) {
      const wav = join(folder, `samples-${length}min.wav`);
      const { seconds } = writeSampleWav(wav, length);
      const run = measure(analyze(wav));
      files.push({
        minutes: length,
        audioSeconds: seconds,
        wavMiB: statSync(wav).size / 2 ** 20,
        ...run,
        realTime: seconds / run.wallSeconds,
        realTimeCpu: seconds / run.cpuSeconds,
      });
      rmSync(wav);
    }
    return {
      machine: `${os.cpus().length} × ${os.cpus()[0]?.model ?? 'CPU'}, Node ${process.version}`,
      loadAverage: os.loadavg()[0],
      package: resolve(packageDir),
      startup,
      files,
    };
  } finally {
    rmSync(folder, { recursive: true, force: true });
  }
}

/** The figures as Markdown lines. */
export function formatOfflineReport(result) {
  const s = (value) => `${value.toFixed(2)} s`;
  const { node, version, clip, clipSeconds } = result.startup;
  return [
    `speechface analyze, installed from ${result.package} (dist/, no src/): ${result.machine}, ` +
      `load average ${result.loadAverage.toFixed(2)} at the end`,
    `start-up: ${clipSeconds.toFixed(1)} s clip ${s(clip.wallSeconds)} wall / ${s(clip.cpuSeconds)} CPU (peak RSS ${clip.peakRssMiB.toFixed(0)} MiB); ` +
      `\`--version\` ${s(version.wallSeconds)} wall / ${s(version.cpuSeconds)} CPU; Node alone ${s(node.wallSeconds)}`,
    '',
    '| audio | WAV | wall | CPU | real time (wall) | real time (CPU) | peak RSS |',
    '| --- | --- | --- | --- | --- | --- | --- |',
    ...result.files.map(
      (file) =>
        `| ${file.minutes} min | ${file.wavMiB.toFixed(0)} MiB | ${s(file.wallSeconds)} | ${s(file.cpuSeconds)} | ` +
        `${file.realTime.toFixed(0)}× | ${file.realTimeCpu.toFixed(0)}× | ${file.peakRssMiB.toFixed(0)} MiB |`,
    ),
  ].join('\n');
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const args = process.argv.slice(2);
  const option = (name) => {
    const index = args.indexOf(name);
    return index < 0 ? undefined : args.splice(index, 2)[1];
  };
  const packageDir = option('--package');
  const model = option('--model');
  const runs = Number(option('--runs') ?? 3);
  const minutes = (args[0] ?? '10,60').split(',').map(Number);
  console.log(formatOfflineReport(await benchOffline({ minutes, model, runs, ...(packageDir ? { packageDir } : {}) })));
}
