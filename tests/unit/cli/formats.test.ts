// `speechface analyze --format ...`: each format checked against what its consumer documents — Rhubarb Lip Sync's
// JSON and TSV (DanielSWolf/rhubarb-lip-sync: JsonExporter, TsvExporter), Live Link Face's CSV columns (as its
// importers for Unreal, Blender and Maya read them), the 15 Oculus visemes; and the help and progress bar.
import { readFile } from 'node:fs/promises';
import { join } from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { encodeWav } from '../../../src/audio/wavFile.ts';
import { liveLinkTimecode } from '../../../src/cli/liveLinkFaceCsv.ts';
import { runCli, type CliIo } from '../../../src/cli/runCli.ts';
import { createFapValues } from '../../../src/fap/fapFrame.ts';
import { FapToArkit } from '../../../src/retarget/fapToArkit.ts';
import { captureIo } from './captureIo.ts';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';

vi.setConfig({ testTimeout: 60_000 });

const root = new URL('../../../', import.meta.url).pathname;
const RANDOM_MODEL = join(root, 'tests/fixtures/models/random-default.json');
const REAL_MODEL = join(root, 'public/models/default.json');
const GRID_WAV = join(root, 'tests/fixtures/audio/grid-s1-bbaf3s.wav'); // 3.00 s, speech then silence from ~1.9 s

const capture = (extra: Partial<CliIo> = {}) => captureIo(RANDOM_MODEL, { writeFile: async () => undefined, ...extra });

async function analyze(format: string, model = RANDOM_MODEL, input = GRID_WAV): Promise<string> {
  const io = capture();
  const code = await runCli(['analyze', input, '--model', model, '--format', format], io);
  expect(io.err).toBe('');
  expect(code).toBe(0);
  return io.out;
}

const SHAPES = /^[A-HX]$/;

interface RhubarbJson {
  metadata: { soundFile: string; duration: number };
  mouthCues: { start: number; end: number; value: string }[];
}

describe('--format rhubarb: the JSON Rhubarb Lip Sync writes', () => {
  it('has metadata { soundFile, duration } and contiguous, merged mouth cues A-H/X from 0 to the end', async () => {
    const text = await analyze('rhubarb');
    const json = JSON.parse(text) as RhubarbJson;
    expect(Object.keys(json)).toEqual(['metadata', 'mouthCues']);
    expect(json.metadata).toEqual({ soundFile: GRID_WAV, duration: 3 });
    const cues = json.mouthCues;
    expect(cues.length).toBeGreaterThan(0);
    expect(cues[0]!.start).toBe(0);
    expect(cues.at(-1)!.end).toBe(3);
    cues.forEach((cue, i) => {
      expect(Object.keys(cue)).toEqual(['start', 'end', 'value']);
      expect(cue.value).toMatch(SHAPES);
      expect(cue.end).toBeGreaterThan(cue.start);
      if (i > 0) {
        expect(cue.start).toBe(cues[i - 1]!.end); // contiguous
        expect(cue.value).not.toBe(cues[i - 1]!.value); // merged
      }
    });
    // Rhubarb's formatDuration: seconds with two decimals, e.g. "start": 0.00.
    expect(text).toMatch(/"duration": 3\.00\n/);
    for (const match of text.matchAll(/"(start|end)": ([\d.]+)/g)) expect(match[2]).toMatch(/^\d+\.\d\d$/);
  });

  it("closes the mouth (X) on the GRID clip's silence with the shipped model", async () => {
    const { mouthCues } = JSON.parse(await analyze('rhubarb', REAL_MODEL)) as RhubarbJson;
    const during = (time: number) => mouthCues.find((cue) => cue.start <= time && time < cue.end)!;
    for (const time of [2.2, 2.5, 2.8]) expect(during(time).value).toBe('X');
    // ... and opens it while "bin blue at f three soon" is spoken.
    expect(mouthCues.some((cue) => cue.end <= 1.9 && cue.value !== 'X')).toBe(true);
  });
});

describe('--format rhubarb-tsv: the TSV Rhubarb Lip Sync writes', () => {
  it('is "start<TAB>value" lines at increasing times, each value A-H/X, ending with the end time and X', async () => {
    const lines = (await analyze('rhubarb-tsv')).trimEnd().split('\n');
    const cues = lines.map((line) => {
      expect(line).toMatch(/^\d+\.\d\d\t[A-HX]$/);
      const [time, value] = line.split('\t');
      return { time: Number(time), value: value! };
    });
    expect(cues[0]!.time).toBe(0);
    for (let i = 1; i < cues.length; i++) expect(cues[i]!.time).toBeGreaterThan(cues[i - 1]!.time);
    for (let i = 1; i < cues.length - 1; i++) expect(cues[i]!.value).not.toBe(cues[i - 1]!.value);
    expect(cues.at(-1)).toEqual({ time: 3, value: 'X' });
  });

  it('gives the same cues as the JSON', async () => {
    const { mouthCues } = JSON.parse(await analyze('rhubarb')) as RhubarbJson;
    const lines = (await analyze('rhubarb-tsv')).trimEnd().split('\n');
    expect(lines.slice(0, -1)).toEqual(mouthCues.map((cue) => `${cue.start.toFixed(2)}\t${cue.value}`));
  });
});

// Live Link Face's CSV columns as its importers read them (Unreal's LiveLinkFaceImporter, the Blender / Maya / Dart
// readers list this header; 61 values after the blend-shape count).
const LIVE_LINK_FACE_HEADER =
  'Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,EyeLookUpLeft,EyeSquintLeft,' +
  'EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,EyeLookOutRight,EyeLookUpRight,EyeSquintRight,' +
  'EyeWideRight,JawForward,JawRight,JawLeft,JawOpen,MouthClose,MouthFunnel,MouthPucker,MouthRight,MouthLeft,' +
  'MouthSmileLeft,MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,MouthDimpleRight,MouthStretchLeft,' +
  'MouthStretchRight,MouthRollLower,MouthRollUpper,MouthShrugLower,MouthShrugUpper,MouthPressLeft,MouthPressRight,' +
  'MouthLowerDownLeft,MouthLowerDownRight,MouthUpperUpLeft,MouthUpperUpRight,BrowDownLeft,BrowDownRight,BrowInnerUp,' +
  'BrowOuterUpLeft,BrowOuterUpRight,CheekPuff,CheekSquintLeft,CheekSquintRight,NoseSneerLeft,NoseSneerRight,' +
  'TongueOut,HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll';

describe('--format arkit-csv: the Live Link Face CSV', () => {
  it("has Live Link Face's exact header, a timecode and 61 values per frame, ARKit weights in [0, 1]", async () => {
    const [header, ...rows] = (await analyze('arkit-csv')).trimEnd().split('\n');
    expect(header).toBe(LIVE_LINK_FACE_HEADER);
    expect(rows.length).toBe(75); // 3 s at 25 frames/s
    for (const row of rows) {
      const [timecode, count, ...values] = row.split(',');
      expect(timecode).toMatch(/^\d\d:\d\d:\d\d:\d\d\.\d{3}$/);
      expect(count).toBe('61');
      expect(values.length).toBe(61);
      const weights = values.slice(0, 52).map(Number);
      expect(weights.every((weight) => weight >= 0 && weight <= 1)).toBe(true);
      expect(values.map(Number).every(Number.isFinite)).toBe(true);
    }
  });

  it("gives each column FapToArkit's weight of its ARKit shape for the frame's FAPs", async () => {
    const json = JSON.parse(await analyze('json', REAL_MODEL)) as { faps: number[]; frames: { values: number[] }[] };
    const [header, ...rows] = (await analyze('arkit-csv', REAL_MODEL)).trimEnd().split('\n');
    const columns = header!.split(',');
    const retarget = new FapToArkit();
    rows.forEach((row, n) => {
      const values = createFapValues();
      json.faps.forEach((fap, k) => (values[fap] = json.frames[n]!.values[k]!));
      const weights = retarget.solve(values);
      const cells = row.split(',');
      for (const shape of ['jawOpen', 'mouthClose', 'mouthFunnel', 'eyeBlinkLeft'] as const) {
        const column = columns.indexOf(`${shape[0]!.toUpperCase()}${shape.slice(1)}`);
        expect(Math.abs(Number(cells[column]) - weights[shape])).toBeLessThan(1e-3); // FAPs rounded to 1e-4 in JSON
      }
    });
  });

  it('writes the timecode as Live Link Face does: HH:MM:SS:FF.fff at 60 frames/s', () => {
    expect(liveLinkTimecode(0)).toBe('00:00:00:00.000');
    expect(liveLinkTimecode(0.04)).toBe('00:00:00:02.400');
    expect(liveLinkTimecode(1.5)).toBe('00:00:01:30.000');
    expect(liveLinkTimecode(3661 + 1 / 60)).toBe('01:01:01:01.000');
  });
});

describe('--format visemes: 15 Oculus viseme weights per frame', () => {
  it('names the 15 visemes and gives 15 finite weights in [0, 1] per frame', async () => {
    const json = JSON.parse(await analyze('visemes', REAL_MODEL)) as {
      frameRateHz: number;
      visemes: string[];
      frames: { time: number; weights: number[] }[];
    };
    expect(json.visemes).toEqual([
      'sil',
      'PP',
      'FF',
      'TH',
      'DD',
      'kk',
      'CH',
      'SS',
      'nn',
      'RR',
      'aa',
      'E',
      'I',
      'O',
      'U',
    ]);
    expect(json.frames.length).toBe(75);
    json.frames.forEach((frame, n) => {
      expect(frame.time).toBeCloseTo(n / json.frameRateHz, 6);
      expect(frame.weights.length).toBe(15);
      expect(frame.weights.every((weight) => Number.isFinite(weight) && weight >= 0 && weight <= 1)).toBe(true);
    });
    // Silence dominates the clip's silent end, not its speech.
    expect(json.frames[70]!.weights[0]).toBeGreaterThan(0.9);
    expect(Math.min(...json.frames.slice(10, 40).map((frame) => frame.weights[0]!))).toBeLessThan(0.8);
  });
});

describe('help and progress', () => {
  it('prints the help of analyze, with every format and an example, for "analyze --help"', async () => {
    const io = capture();
    expect(await runCli(['analyze', '--help'], io)).toBe(0);
    for (const format of ['csv', 'json', 'arkit-csv', 'visemes', 'rhubarb', 'rhubarb-tsv'])
      expect(io.out).toMatch(new RegExp(`^ +(--format +)?${format} `, 'm'));
    expect(io.out).toMatch(/Example:\n +npx speechface analyze /);
    expect(io.out).toMatch(/ffmpeg/);
  });

  const folder = mkdtempSync(join(tmpdir(), 'speechface-cli-progress-'));
  const longWav = join(folder, 'long.wav');
  const seconds = 12;
  writeFileSync(
    longWav,
    encodeWav(
      Float32Array.from({ length: seconds * 16000 }, (_, i) => 0.3 * Math.sin((2 * Math.PI * 180 * i) / 16000)),
      16000,
    ),
  );

  it('draws a progress bar on stderr for a long input when stderr is a terminal, and clears it', async () => {
    const io = capture({ stderrIsTerminal: true });
    expect(await runCli(['analyze', longWav, '--model', RANDOM_MODEL], io)).toBe(0);
    const draws = io.err.split('\r').filter((part) => part.startsWith('['));
    expect(draws.length).toBeGreaterThan(2);
    expect(draws.length).toBeLessThanOrEqual(101);
    expect(draws.at(-1)).toMatch(/^\[#{30}\] 100% {2}12\.0 \/ 12\.0 s/);
    expect(io.err.endsWith('\r\x1b[2K')).toBe(true);
    expect(io.out.trimEnd().split('\n').length).toBe(1 + seconds * 25);
  });

  it('draws nothing when stderr is not a terminal (piped), nor for a short input', async () => {
    const piped = capture({ stderrIsTerminal: false });
    expect(await runCli(['analyze', longWav, '--model', RANDOM_MODEL], piped)).toBe(0);
    expect(piped.err).toBe('');
    const short = capture({ stderrIsTerminal: true });
    expect(await runCli(['analyze', GRID_WAV, '--model', RANDOM_MODEL], short)).toBe(0);
    expect(short.err).toBe('');
  });
});
