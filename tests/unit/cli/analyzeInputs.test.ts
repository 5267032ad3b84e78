// `speechface analyze` on the inputs users hand it: every WAV variant gives the same frames, a bad file exits 1
// with a typed error naming the file and the fix, and the input is read in blocks (bounded memory).
import { mkdtempSync, writeFileSync } from 'node:fs';
import { readFile } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { encodeWav, memoryByteReader } from '../../../src/audio/wavFile.ts';
import { runCli } from '../../../src/cli/runCli.ts';
import { ANALYSIS_BLOCK_SAMPLES } from '../../../src/inference/analyzeAudio.ts';
import { captureIo } from './captureIo.ts';

vi.setConfig({ testTimeout: 60_000 });

const folder = mkdtempSync(join(tmpdir(), 'speechface-cli-inputs-'));
const MODEL = new URL('../../fixtures/models/random-default.json', import.meta.url).pathname;

/** The CLI's I/O on files in `folder`; `openFile` is the block reader bin/speechface.mjs gives. */
function capture(withBlocks: boolean) {
  const reads: number[] = [];
  const io = captureIo(MODEL, { writeFile: async () => undefined });
  if (withBlocks)
    io.openFile = async (path) => {
      const reader = memoryByteReader(new Uint8Array(await readFile(path)));
      const read = (position: number, length: number) => (reads.push(length), reader.read(position, length));
      return { size: reader.size, read, close: async () => undefined };
    };
  return { io, reads };
}

function file(name: string, bytes: Uint8Array): string {
  const path = join(folder, name);
  writeFileSync(path, bytes);
  return path;
}

/** 2 s of a voice-like tone at `rateHz`, `[frames · channels]` interleaved, every channel the same. */
function tone(rateHz: number, channels = 1, seconds = 2): Float32Array {
  const frames = Math.round(seconds * rateHz);
  return Float32Array.from({ length: frames * channels }, (_, i) => {
    const t = Math.floor(i / channels) / rateHz;
    return 0.5 * Math.sin(2 * Math.PI * 180 * t) * (0.6 + 0.4 * Math.sin(2 * Math.PI * 3 * t));
  });
}

async function analyze(path: string, withBlocks = true) {
  const { io, reads } = capture(withBlocks);
  const code = await runCli(['analyze', path], io);
  return { code, out: io.out, err: io.err, reads };
}

describe('speechface analyze: WAV variants', () => {
  it('gives the same frames for the same samples whatever the container: streamed header, EXTENSIBLE, 6 channels, 64-bit float', async () => {
    const streamed = encodeWav(tone(16000), 16000);
    new DataView(streamed.buffer).setUint32(4, 0xffffffff, true);
    new DataView(streamed.buffer).setUint32(40, 0xffffffff, true);
    const pairs = [
      ['plain16.wav', encodeWav(tone(16000), 16000), 'streamed16.wav', streamed],
      [
        'mono24.wav',
        encodeWav(tone(16000), 16000, { bitsPerSample: 24 }),
        'ext24x6.wav',
        encodeWav(tone(16000, 6), 16000, { channels: 6, bitsPerSample: 24, extensible: true }),
      ],
      [
        'float32.wav',
        encodeWav(tone(16000), 16000, { bitsPerSample: -32 }),
        'float64.wav',
        encodeWav(tone(16000), 16000, { bitsPerSample: -64, extensible: true }),
      ],
    ] as const;
    for (const [referenceName, referenceBytes, name, bytes] of pairs) {
      const reference = await analyze(file(referenceName, referenceBytes));
      const result = await analyze(file(name, bytes));
      expect(reference.code, reference.err).toBe(0);
      expect(result.code, result.err).toBe(0);
      expect(reference.out.trimEnd().split('\n').length).toBe(1 + 2 * 25); // header + 2 s at 25 frames/s
      // The 6-channel average may differ from the mono sample by one float32 rounding; the text rounds to 1e-4.
      const rows = reference.out.trimEnd().split('\n');
      result.out
        .trimEnd()
        .split('\n')
        .forEach((row, n) => {
          if (n === 0) return expect(row).toBe(rows[0]);
          const a = row.split(',').map(Number);
          const b = rows[n]!.split(',').map(Number);
          a.forEach((value, k) => expect(Math.abs(value - b[k]!)).toBeLessThanOrEqual(1e-3));
        });
    }
  });

  for (const rateHz of [8000, 22050, 44100, 96000]) {
    it(`analyses a ${rateHz} Hz stereo file: one row per 40 ms, all finite`, async () => {
      const result = await analyze(file(`r${rateHz}.wav`, encodeWav(tone(rateHz, 2), rateHz, { channels: 2 })));
      expect(result.code, result.err).toBe(0);
      const rows = result.out.trimEnd().split('\n').slice(1);
      expect(rows.length).toBe(50);
      for (const row of rows) expect(row.split(',').map(Number).every(Number.isFinite)).toBe(true);
    });
  }

  it('reads the input in blocks of at most one analysis block and equals reading it whole', async () => {
    const path = file('long.wav', encodeWav(tone(48000, 2, 12), 48000, { channels: 2, bitsPerSample: 24 }));
    const blocks = await analyze(path, true);
    const whole = await analyze(path, false);
    expect(blocks.code).toBe(0);
    expect(blocks.out).toBe(whole.out);
    expect(Math.max(...blocks.reads)).toBeLessThanOrEqual(ANALYSIS_BLOCK_SAMPLES * 6); // frames × 6 bytes
    expect(blocks.reads.length).toBeGreaterThan(8); // 12 s at 48 kHz is 9 blocks, plus the header reads
  });
});

describe('speechface analyze: bad input exits 1 with a typed error naming the file', () => {
  const nanFloat = tone(16000);
  nanFloat[20000] = NaN;
  const loudFloat = tone(16000).map((value) => value * 40); // integer-scale floats
  const truncatedHeader = encodeWav(tone(16000), 16000).subarray(0, 30);
  const cases: [string, Uint8Array, RegExp][] = [
    ['an empty file', new Uint8Array(0), /UNSUPPORTED_INPUT: .*empty\.wav: the file is empty/],
    ['a text file', new TextEncoder().encode('not audio'), /UNSUPPORTED_INPUT: .*text\.wav: not a RIFF\/WAVE file/],
    ['a header cut off inside fmt', truncatedHeader, /UNSUPPORTED_INPUT: .*cut\.wav: the file ends inside its "fmt "/],
    [
      'a header with no samples',
      encodeWav(new Float32Array(0), 16000),
      /UNSUPPORTED_INPUT: .*nodata\.wav: it holds no audio/,
    ],
    ['NaN in a float file', encodeWav(nanFloat, 16000, { bitsPerSample: -32 }), /nan\.wav: sample 20000 is NaN/],
    [
      'floats at integer scale',
      encodeWav(loudFloat, 16000, { bitsPerSample: -32 }),
      /loud\.wav: sample \d+ is -?\d+\.?\d*, outside \[-1, 1\]/,
    ],
    ['a 192 kHz file', encodeWav(tone(8000), 192000), /r192k\.wav has sample rate 192000 Hz/],
    ['a 4 kHz file', encodeWav(tone(8000), 4000), /r4k\.wav has sample rate 4000 Hz/],
  ];
  const names = ['empty', 'text', 'cut', 'nodata', 'nan', 'loud', 'r192k', 'r4k'];
  cases.forEach(([what, bytes, message], i) => {
    it(`refuses ${what}`, async () => {
      const result = await analyze(file(`${names[i]}.wav`, bytes));
      expect(result.code).toBe(1);
      expect(result.out).toBe('');
      expect(result.err).toMatch(message);
      expect(result.err).toMatch(/Fix: /);
    });
  });

  it('refuses a missing file and a folder', async () => {
    const missing = await analyze(join(folder, 'nope.wav'));
    expect(missing.code).toBe(1);
    expect(missing.err).toMatch(/UNSUPPORTED_INPUT: the input .*nope\.wav does not exist/);
    const directory = await analyze(folder, false);
    expect(directory.code).toBe(1);
    expect(directory.err).toMatch(/UNSUPPORTED_INPUT: the input /);
  });
});
