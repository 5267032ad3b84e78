// `speechface analyze` on compressed audio and video through ffmpeg (made here by ffmpeg from the GRID clip), a
// folder in with one output per file, and the typed error when nothing can decode a file (no ffmpeg on PATH).
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readdirSync, readFileSync, writeFileSync, mkdirSync, copyFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it, vi } from 'vitest';
import { createNodeIo } from '../../../bin/nodeIo.mjs';
import { openWithFfmpeg, type RunProcess } from '../../../src/cli/ffmpegAudio.ts';
import { runCli, type CliIo } from '../../../src/cli/runCli.ts';

vi.setConfig({ testTimeout: 60_000, hookTimeout: 60_000 });

const root = new URL('../../../', import.meta.url).pathname;
const REAL_MODEL = join(root, 'public/models/default.json');
const RANDOM_MODEL = join(root, 'tests/fixtures/models/random-default.json');
const GRID_WAV = join(root, 'tests/fixtures/audio/grid-s1-bbaf3s.wav');
const folder = mkdtempSync(join(tmpdir(), 'speechface-cli-ffmpeg-'));

/** bin/speechface.mjs's I/O (real files, real ffmpeg), its output captured. */
function nodeIo(env?: NodeJS.ProcessEnv) {
  const io = createNodeIo(env ? { env } : {}) as CliIo & { out: string; err: string };
  io.out = '';
  io.err = '';
  io.stdout = (text) => void (io.out += text);
  io.stderr = (text) => void (io.err += text);
  io.defaultModel = REAL_MODEL;
  return io;
}

const ffmpeg = (...args: string[]) => execFileSync('ffmpeg', ['-v', 'error', '-y', ...args], { stdio: 'pipe' });

/** `[frames, faps]` from the CLI's CSV. */
function csvValues(text: string): number[][] {
  return text
    .trimEnd()
    .split('\n')
    .slice(1)
    .map((row) => row.split(',').slice(1).map(Number));
}

function pearson(a: readonly number[], b: readonly number[]): number {
  const mean = (x: readonly number[]) => x.reduce((s, v) => s + v, 0) / x.length;
  const ma = mean(a);
  const mb = mean(b);
  let ab = 0;
  let aa = 0;
  let bb = 0;
  a.forEach((v, i) => {
    ab += (v - ma) * (b[i]! - mb);
    aa += (v - ma) ** 2;
    bb += (b[i]! - mb) ** 2;
  });
  return ab / Math.sqrt(aa * bb);
}

const ENCODINGS = {
  'grid.flac': [],
  'grid.mp3': ['-b:a', '128k'],
  'grid.ogg': ['-c:a', 'libvorbis'],
  'grid.opus': ['-c:a', 'libopus', '-b:a', '64k'],
  'grid.m4a': ['-c:a', 'aac', '-b:a', '128k'],
} as const;

let wavFrames: number[][];

beforeAll(async () => {
  for (const [name, args] of Object.entries(ENCODINGS)) ffmpeg('-i', GRID_WAV, ...args, join(folder, name));
  // A video file: 3 s of a test pattern with the clip as its audio track.
  ffmpeg(
    ...['-f', 'lavfi', '-i', 'testsrc=size=64x48:rate=10:duration=3', '-i', GRID_WAV],
    ...['-c:v', 'mpeg4', '-c:a', 'aac', '-shortest', join(folder, 'grid-video.mp4')],
  );
  const io = nodeIo();
  expect(await runCli(['analyze', GRID_WAV], io)).toBe(0);
  wavFrames = csvValues(io.out);
});

describe('speechface analyze through ffmpeg', () => {
  // Lossless FLAC gives the WAV's samples, so the WAV's FAPs to the CSV's rounding. Lossy codecs change the
  // samples (a 128 kb/s mp3 keeps ~30 dB SNR) and shift them by the encoder's leftover delay: every FAP track
  // still follows the WAV's: r > 0.98 where it moves (measured: 0.994 for Vorbis, ≥ 0.999 for the others).
  for (const name of Object.keys(ENCODINGS))
    it(`decodes ${name} to frames close to the WAV's`, async () => {
      const io = nodeIo();
      expect(await runCli(['analyze', join(folder, name)], io)).toBe(0);
      expect(io.err).toBe('');
      const frames = csvValues(io.out);
      expect(Math.abs(frames.length - wavFrames.length)).toBeLessThanOrEqual(1);
      const count = Math.min(frames.length, wavFrames.length);
      if (name.endsWith('.flac')) {
        expect(frames.length).toBe(wavFrames.length);
        let worst = 0;
        frames.forEach((row, n) => row.forEach((v, k) => (worst = Math.max(worst, Math.abs(v - wavFrames[n]![k]!)))));
        expect(worst).toBeLessThan(2e-3);
        return;
      }
      const jaw = (rows: number[][]) => rows.slice(0, count).map((row) => row[0]!); // fap3, open_jaw
      expect(pearson(jaw(frames), jaw(wavFrames))).toBeGreaterThan(0.98);
      for (let k = 0; k < wavFrames[0]!.length; k++) {
        const track = wavFrames.slice(0, count).map((row) => row[k]!);
        const spread = Math.max(...track) - Math.min(...track);
        if (spread < 50) continue; // a FAP that barely moves on this clip has no shape to follow
        expect(
          pearson(
            frames.slice(0, count).map((row) => row[k]!),
            track,
          ),
        ).toBeGreaterThan(0.98);
      }
    });

  it('reads the audio track of a video file', async () => {
    const io = nodeIo();
    expect(await runCli(['analyze', join(folder, 'grid-video.mp4'), '--format', 'rhubarb'], io)).toBe(0);
    const json = JSON.parse(io.out) as { metadata: { duration: number }; mouthCues: { value: string }[] };
    expect(json.metadata.duration).toBeCloseTo(3, 1);
    expect(json.mouthCues.some((cue) => cue.value !== 'X')).toBe(true);
  });

  it('refuses a file ffmpeg cannot decode with UNSUPPORTED_INPUT naming it', async () => {
    const path = join(folder, 'broken.mp3');
    writeFileSync(path, new TextEncoder().encode('this is not an mp3 at all'.repeat(40)));
    const io = nodeIo();
    expect(await runCli(['analyze', path], io)).toBe(1);
    expect(io.err).toMatch(/UNSUPPORTED_INPUT: .*broken\.mp3: ffmpeg cannot read a \.mp3 file: /);
    expect(io.out).toBe('');
  });
});

describe('the ffmpeg pipe', () => {
  it('reassembles floats split across pipe chunks and clips overshoot to [-1, 1]', async () => {
    const samples = Float32Array.from({ length: 1001 }, (_, i) => 1.2 * Math.sin(i / 7));
    const bytes = new Uint8Array(samples.buffer);
    const started: string[] = [];
    // ffprobe's JSON and ffmpeg's f32le bytes in 7-byte chunks, as a pipe may cut them.
    const run: RunProcess = (command) => {
      started.push(command);
      const output =
        command === 'ffprobe'
          ? [new TextEncoder().encode('{"streams":[{"sample_rate":"22050"}],"format":{"duration":"0.045"}}')]
          : Array.from({ length: Math.ceil(bytes.length / 7) }, (_, i) => bytes.slice(i * 7, i * 7 + 7));
      return {
        stdout: (async function* () {
          yield* output;
        })(),
        exited: Promise.resolve({ exitCode: 0, stderr: '' }),
        kill: () => undefined,
      };
    };
    const stream = await openWithFfmpeg(run, 'x.ogg', 'Ogg audio');
    expect(stream.sampleRateHz).toBe(22050);
    expect(stream.seconds).toBeCloseTo(0.045, 6);
    const decoded: number[] = [];
    for await (const block of stream.blocks) decoded.push(...block);
    await stream.close();
    expect(started).toEqual(['ffprobe', 'ffmpeg']);
    expect(decoded.length).toBe(samples.length);
    decoded.forEach((value, i) => expect(value).toBe(Math.fround(Math.min(1, Math.max(-1, samples[i]!)))));
  });
});

describe('speechface analyze without ffmpeg', () => {
  it('refuses an mp3 with UNSUPPORTED_INPUT naming the file, its format and the fix (install ffmpeg)', async () => {
    const io = nodeIo({ PATH: join(folder, 'no-ffmpeg-here') });
    expect(await runCli(['analyze', join(folder, 'grid.mp3')], io)).toBe(1);
    expect(io.err).toMatch(
      /UNSUPPORTED_INPUT: .*grid\.mp3 is MP3 audio, which speechface reads through ffmpeg, and ffmpeg was not found; install ffmpeg/,
    );
    expect(io.err).toMatch(/apt install ffmpeg/);
    expect(io.err).toMatch(/Fix: /);
    expect(io.out).toBe('');
  });

  it('names FLAC, Ogg and MP4 by their bytes, whatever the file is called', async () => {
    const io = nodeIo({ PATH: '' });
    io.runProcess = undefined; // a host without processes (the browser build of the CLI code)
    for (const [name, format] of [
      ['grid.flac', 'FLAC audio'],
      ['grid.ogg', 'Ogg \\(Vorbis/Opus\\) audio'],
      ['grid.m4a', 'MP4/M4A'],
    ]) {
      const renamed = join(folder, `${name}.bin`);
      copyFileSync(join(folder, name!), renamed);
      io.err = '';
      expect(await runCli(['analyze', renamed], io)).toBe(1);
      expect(io.err).toMatch(new RegExp(`UNSUPPORTED_INPUT: .*${name}\\.bin is ${format}`));
    }
  });

  it('still reads WAV itself', async () => {
    const io = nodeIo({ PATH: '' });
    expect(await runCli(['analyze', GRID_WAV, '--model', RANDOM_MODEL], io)).toBe(0);
    expect(io.out.trimEnd().split('\n').length).toBe(1 + 75);
  });
});

describe('speechface analyze FOLDER --out DIR', () => {
  it('writes one output per audio file, name.ext → DIR/name.<format ext>, and skips other files', async () => {
    const input = join(folder, 'takes');
    mkdirSync(input);
    copyFileSync(GRID_WAV, join(input, 'first.wav'));
    copyFileSync(join(folder, 'grid.flac'), join(input, 'second.flac'));
    writeFileSync(join(input, 'notes.txt'), 'not audio');
    const out = join(folder, 'cues');
    const io = nodeIo();
    expect(await runCli(['analyze', input, '--format', 'rhubarb-tsv', '--model', RANDOM_MODEL, '--out', out], io)).toBe(
      0,
    );
    expect(io.err).toBe('');
    expect(readdirSync(out).sort()).toEqual(['first.tsv', 'second.tsv']);
    // The same samples in both: the same cues.
    expect(readFileSync(join(out, 'second.tsv'), 'utf8')).toBe(readFileSync(join(out, 'first.tsv'), 'utf8'));
    expect(readFileSync(join(out, 'first.tsv'), 'utf8')).toMatch(/^0\.00\t[A-HX]\n/);
  });

  it('keeps the extension in the output name when two inputs share a name (take.wav, take.flac)', async () => {
    const input = join(folder, 'same-name');
    mkdirSync(input);
    copyFileSync(GRID_WAV, join(input, 'take.wav'));
    copyFileSync(join(folder, 'grid.flac'), join(input, 'take.flac'));
    copyFileSync(GRID_WAV, join(input, 'other.wav'));
    const out = join(folder, 'same-name-out');
    const io = nodeIo();
    expect(await runCli(['analyze', input, '--model', RANDOM_MODEL, '--out', out], io)).toBe(0);
    expect(readdirSync(out).sort()).toEqual(['other.csv', 'take.flac.csv', 'take.wav.csv']);
  });

  it('goes on past a bad file, names it and exits 1', async () => {
    const input = join(folder, 'mixed');
    mkdirSync(input);
    copyFileSync(GRID_WAV, join(input, 'good.wav'));
    writeFileSync(join(input, 'bad.wav'), 'not audio');
    const out = join(folder, 'mixed-out');
    const io = nodeIo();
    expect(await runCli(['analyze', input, '--model', RANDOM_MODEL, '--out', out], io)).toBe(1);
    expect(io.err).toMatch(/UNSUPPORTED_INPUT: .*bad\.wav: not a RIFF\/WAVE file/);
    expect(readdirSync(out)).toEqual(['good.csv']);
  });

  it('needs --out for a folder (exit 2) and refuses a folder with no audio', async () => {
    const io = nodeIo();
    expect(await runCli(['analyze', folder, '--model', RANDOM_MODEL], io)).toBe(2);
    expect(io.err).toMatch(/is a folder: give --out DIR/);
    const empty = join(folder, 'empty');
    mkdirSync(empty);
    writeFileSync(join(empty, 'readme.txt'), 'no audio');
    const none = nodeIo();
    expect(await runCli(['analyze', empty, '--model', RANDOM_MODEL, '--out', join(folder, 'x')], none)).toBe(1);
    expect(none.err).toMatch(/UNSUPPORTED_INPUT: the folder .*empty holds no audio or video file/);
  });
});
