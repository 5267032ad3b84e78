// Benchmark: `speechface analyze` on long WAV files, to show that its memory is bounded (it reads and analyses
// the file in blocks). Writes a synthetic voice-like WAV of each length to the temp folder (16 kHz mono 16-bit, or
// the rate given), runs bin/speechface.mjs on it, and prints that process's peak RSS and its speed (wall clock,
// including Node's start and the model load).
// Prints, never fails on a figure. Usage:
//   node scripts/bench-long-file.mjs [minutes,...] [model.json] [rateHz]   (default: 1,10,60 and the shipped default)
// The 60-minute run takes several minutes of one core.
import { spawnSync } from 'node:child_process';
import { closeSync, mkdtempSync, openSync, rmSync, statSync, writeSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { pcm16WavHeader } from './bench-offline.mjs';

const root = fileURLToPath(new URL('..', import.meta.url));

/** Printed by the CLI's process as it exits (a module preloaded with --import): its own peak RSS, KiB. */
const REPORT_PEAK_RSS =
  "data:text/javascript,process.on('exit',()=>process.stderr.write('peak-rss-kib '+process.resourceUsage().maxRSS+'\\n'))";

/** Writes `minutes` of a voice-like signal (harmonics of a gliding pitch, syllable-rate envelope, pauses). */
function writeLongWav(path, minutes, rateHz) {
  const frames = Math.round(minutes * 60 * rateHz);
  const fd = openSync(path, 'w');
  writeSync(fd, pcm16WavHeader(frames, rateHz));
  const block = Buffer.alloc(rateHz * 2); // one second
  let phase = 0;
  for (let second = 0; second < frames / rateHz; second += 1) {
    for (let i = 0; i < rateHz; i += 1) {
      const t = second + i / rateHz;
      const pitchHz = 120 + 30 * Math.sin(2 * Math.PI * 0.3 * t);
      phase += (2 * Math.PI * pitchHz) / rateHz;
      const envelope = Math.max(0, Math.sin(2 * Math.PI * 4 * t)) * (Math.sin(2 * Math.PI * 0.1 * t) > -0.5 ? 1 : 0);
      const voice = (Math.sin(phase) + 0.5 * Math.sin(2 * phase) + 0.25 * Math.sin(3 * phase)) / 1.75;
      block.writeInt16LE(Math.round(0.5 * envelope * voice * 32767), 2 * i);
    }
    writeSync(fd, block);
  }
  closeSync(fd);
}

const minutesList = (process.argv[2] ?? '1,10,60').split(',').map(Number);
const model = process.argv[3] ?? join(root, 'public/models/default.json');
const rateHz = Number(process.argv[4] ?? 16000);
const folder = mkdtempSync(join(tmpdir(), 'speechface-bench-long-'));
console.log(`speechface analyze on long files: ${model.split('/').pop()}, ${rateHz} Hz mono 16-bit input`);
console.log('| audio | file | peak RSS | analysis | speed |');
console.log('| --- | --- | --- | --- | --- |');
try {
  for (const minutes of minutesList) {
    const wav = join(folder, `long-${minutes}min.wav`);
    writeLongWav(wav, minutes, rateHz);
    const started = performance.now();
    const child = spawnSync(
      process.execPath,
      [
        '--import',
        REPORT_PEAK_RSS,
        join(root, 'bin/speechface.mjs'),
        'analyze',
        wav,
        '--model',
        model,
        '--out',
        `${wav}.csv`,
      ],
      { encoding: 'utf8' },
    );
    const seconds = (performance.now() - started) / 1000;
    if (child.status !== 0) throw new Error(`the CLI failed on ${minutes} min: ${child.stderr}`);
    const maxRssKiB = Number(/peak-rss-kib (\d+)/.exec(child.stderr)?.[1]);
    const fileMiB = statSync(wav).size / 2 ** 20;
    const csvMiB = statSync(`${wav}.csv`).size / 2 ** 20;
    console.log(
      `| ${minutes} min | ${fileMiB.toFixed(0)} MiB WAV → ${csvMiB.toFixed(0)} MiB CSV | ${(maxRssKiB / 1024).toFixed(0)} MiB | ` +
        `${seconds.toFixed(1)} s | ${((minutes * 60) / seconds).toFixed(1)}× real time |`,
    );
    rmSync(wav);
    rmSync(`${wav}.csv`);
  }
} finally {
  rmSync(folder, { recursive: true, force: true });
}
