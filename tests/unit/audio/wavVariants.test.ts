// The WAV parser on the files met in practice: EXTENSIBLE headers, extra chunks before fmt, odd chunk sizes,
// streamed headers, cut-off files, many channels and rates; and a typed error naming the fault for the rest.
import { describe, expect, it } from 'vitest';
import {
  decodeWav,
  encodeWav,
  memoryByteReader,
  readWavBlocks,
  readWavLayout,
  wavLayoutOf,
} from '../../../src/audio/wavFile.ts';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { ascii, fmtBody, pcm16, riffFile } from './wavRiff.ts';

const tone = Float32Array.from({ length: 300 }, (_, i) => 0.7 * Math.sin(i / 5));
const values = [1000, -2000, 3000, -4000, 16384]; // 16-bit PCM

function expectSamples(actual: Float32Array, expected: readonly number[], tolerance: number): void {
  expect(actual.length).toBe(expected.length);
  expected.forEach((value, i) => expect(Math.abs(actual[i]! - value)).toBeLessThanOrEqual(tolerance));
}

function refusal(bytes: Uint8Array, label = 'clip.wav'): Error {
  try {
    decodeWav(bytes, label);
  } catch (error) {
    expect(isSpeechFaceError(error, 'UNSUPPORTED_INPUT')).toBe(true);
    expect((error as Error).message).toMatch(new RegExp(`^UNSUPPORTED_INPUT: ${label}: .*Fix: `));
    return error as Error;
  }
  throw new Error('expected UNSUPPORTED_INPUT');
}

describe('WAV variants that decode', () => {
  for (const bits of [8, 16, 24, 32, -32, -64] as const) {
    it(`reads WAVE_FORMAT_EXTENSIBLE ${bits < 0 ? `${-bits}-bit float` : `${bits}-bit PCM`} like the plain header`, () => {
      const plain = decodeWav(encodeWav(tone, 48000, { bitsPerSample: bits }));
      const extensible = decodeWav(encodeWav(tone, 48000, { bitsPerSample: bits, extensible: true }));
      expect(extensible.format).toBe(bits < 0 ? 'float' : 'pcm');
      expect(extensible.bitsPerSample).toBe(Math.abs(bits));
      expect(Array.from(extensible.samples)).toEqual(Array.from(plain.samples));
    });
  }

  it('skips LIST and other chunks before "fmt ", odd-sized ones with their pad byte', () => {
    const bytes = riffFile([
      { id: 'LIST', body: Uint8Array.from(ascii('INFOISFT')) },
      { id: 'junk', body: Uint8Array.of(1, 2, 3) }, // odd: one pad byte follows
      { id: 'fmt ', body: fmtBody(1, 1, 16000, 16) },
      { id: 'fact', body: Uint8Array.of(5, 0, 0, 0) },
      { id: 'data', body: pcm16(values) },
    ]);
    const decoded = decodeWav(bytes);
    expect(decoded.sampleRateHz).toBe(16000);
    expectSamples(
      decoded.samples,
      values.map((v) => v / 32768),
      0,
    );
  });

  it('reads an odd-sized data chunk (8-bit mono, 5 bytes) and a chunk after its pad byte is ignored', () => {
    const bytes = riffFile([
      { id: 'fmt ', body: fmtBody(1, 1, 8000, 8) },
      { id: 'data', body: Uint8Array.of(128, 192, 64, 255, 0) },
      { id: 'LIST', body: Uint8Array.from(ascii('INFO')) },
    ]);
    expectSamples(decodeWav(bytes).samples, [0, 0.5, -0.5, 127 / 128, -1], 0);
  });

  it('reads a "data" chunk placed before "fmt " when its size is stated', () => {
    const bytes = riffFile([
      { id: 'data', body: pcm16(values) },
      { id: 'fmt ', body: fmtBody(1, 1, 22050, 16) },
    ]);
    expectSamples(
      decodeWav(bytes).samples,
      values.map((v) => v / 32768),
      0,
    );
  });

  for (const streamed of [0, 0xffffffff]) {
    it(`reads to the end of the file when a streaming writer left the sizes at 0x${streamed.toString(16)}`, () => {
      const bytes = riffFile(
        [
          { id: 'fmt ', body: fmtBody(1, 1, 16000, 16) },
          { id: 'data', body: pcm16(values), declaredSize: streamed },
        ],
        { riffSize: streamed },
      );
      expectSamples(
        decodeWav(bytes).samples,
        values.map((v) => v / 32768),
        0,
      );
    });
  }

  it('reads an RF64 file whose 32-bit sizes say 0xFFFFFFFF to the end of the file', () => {
    const bytes = riffFile([
      { id: 'ds64', body: new Uint8Array(28) },
      { id: 'fmt ', body: fmtBody(1, 1, 16000, 16) },
      { id: 'data', body: pcm16(values), declaredSize: 0xffffffff },
    ]);
    bytes.set(ascii('RF64'), 0);
    expectSamples(
      decodeWav(bytes).samples,
      values.map((v) => v / 32768),
      0,
    );
  });

  it('reads the whole frames of a file cut off inside its data (the partial last frame dropped)', () => {
    const whole = encodeWav(tone, 16000, { channels: 2, bitsPerSample: 24 }); // 6 bytes a frame
    const cut = whole.subarray(0, whole.length - 200);
    const decoded = decodeWav(cut);
    expect(decoded.samples.length).toBe(Math.floor((cut.length - 44) / 6));
    expect(Array.from(decoded.samples)).toEqual(
      Array.from(decodeWav(whole).samples.subarray(0, decoded.samples.length)),
    );
  });

  for (let channels = 1; channels <= 8; channels += 1) {
    it(`mixes ${channels} channel${channels > 1 ? 's' : ''} down to their average`, () => {
      const frames = 50;
      const interleaved = Float32Array.from({ length: frames * channels }, (_, i) => ((i % channels) - 3) / 8);
      const mean = Array.from({ length: channels }, (_, c) => (c - 3) / 8).reduce((a, b) => a + b) / channels;
      const decoded = decodeWav(encodeWav(interleaved, 44100, { channels, bitsPerSample: -32, extensible: true }));
      expect(decoded.channels).toBe(channels);
      expectSamples(decoded.samples, new Array<number>(frames).fill(mean), 1e-7);
    });
  }

  for (const rateHz of [8000, 11025, 16000, 22050, 32000, 44100, 48000, 88200, 96000]) {
    it(`keeps the stated rate ${rateHz} Hz`, () => {
      expect(decodeWav(encodeWav(tone, rateHz)).sampleRateHz).toBe(rateHz);
    });
  }

  it('streams the same samples in blocks as decoding the file whole, reading only the header up front', async () => {
    const bytes = encodeWav(tone, 16000, { channels: 3, bitsPerSample: 24, extensible: true });
    const reads: number[] = [];
    const reader = memoryByteReader(bytes);
    const counting = {
      size: reader.size,
      read: (at: number, length: number) => (reads.push(length), reader.read(at, length)),
    };
    const layout = await readWavLayout(counting, 'clip.wav');
    expect(layout).toEqual(wavLayoutOf(bytes));
    expect(Math.max(...reads)).toBeLessThanOrEqual(40); // chunk headers and the fmt body only
    const blocks: Float32Array[] = [];
    for await (const block of readWavBlocks(counting, layout, 7)) blocks.push(block);
    expect(blocks.every((block) => block.length <= 7)).toBe(true);
    const streamed = Float32Array.from(blocks.flatMap((block) => Array.from(block)));
    expect(Array.from(streamed)).toEqual(Array.from(decodeWav(bytes).samples));
  });
});

describe('WAV files refused with UNSUPPORTED_INPUT naming the fault', () => {
  const fmt16 = { id: 'fmt ', body: fmtBody(1, 1, 16000, 16) };
  const cases: [string, Uint8Array, RegExp][] = [
    ['an empty file', new Uint8Array(0), /empty \(0 bytes\)/],
    ['a file shorter than a RIFF header', Uint8Array.from(ascii('RIFF\0\0')), /not a RIFF\/WAVE file/],
    ['a text file', new TextEncoder().encode('hello, this is not audio at all'), /not a RIFF\/WAVE file/],
    ['an MP3', Uint8Array.of(0x49, 0x44, 0x33, 4, 0, 0, 0, 0, 0, 0, 0xff, 0xfb, 0x90), /not a RIFF\/WAVE file/],
    [
      'a RIFF file of another form (AVI)',
      Uint8Array.from([...ascii('RIFF'), 4, 0, 0, 0, ...ascii('AVI ')]),
      /not a RIFF\/WAVE/,
    ],
    ['a header with no chunks', riffFile([]), /no "fmt " chunk/],
    ['no data chunk', riffFile([fmt16]), /no "data" chunk/],
    ['no fmt chunk', riffFile([{ id: 'data', body: pcm16(values) }]), /no "fmt " chunk before its "data"/],
    ['a file cut off inside "fmt "', riffFile([fmt16]).subarray(0, 30), /ends inside its "fmt " chunk/],
    ['a fmt chunk of 14 bytes', riffFile([{ id: 'fmt ', body: new Uint8Array(14) }]), /"fmt " chunk has 14 bytes/],
    [
      'a streamed data chunk before fmt',
      riffFile([{ id: 'data', body: pcm16(values), declaredSize: 0 }, fmt16]),
      /no "fmt " chunk before its "data" chunk/,
    ],
    [
      '0 channels',
      riffFile([
        { id: 'fmt ', body: fmtBody(1, 0, 16000, 16) },
        { id: 'data', body: pcm16(values) },
      ]),
      /0 channels/,
    ],
    [
      'a rate of 0 Hz',
      riffFile([
        { id: 'fmt ', body: fmtBody(1, 1, 0, 16) },
        { id: 'data', body: pcm16(values) },
      ]),
      /0 Hz/,
    ],
    [
      'ADPCM',
      riffFile([
        { id: 'fmt ', body: fmtBody(2, 1, 16000, 4) },
        { id: 'data', body: pcm16(values) },
      ]),
      /format code is 2/,
    ],
    [
      '12-bit PCM',
      riffFile([
        { id: 'fmt ', body: fmtBody(1, 1, 16000, 12) },
        { id: 'data', body: pcm16(values) },
      ]),
      /12-bit PCM/,
    ],
    [
      '16-bit float',
      riffFile([
        { id: 'fmt ', body: fmtBody(3, 1, 16000, 16) },
        { id: 'data', body: pcm16(values) },
      ]),
      /16-bit float/,
    ],
    [
      'a header only (data chunk of 0 bytes)',
      riffFile([fmt16, { id: 'data', body: new Uint8Array(0) }]),
      /holds no audio/,
    ],
    [
      'a data chunk shorter than one frame',
      riffFile([
        { id: 'fmt ', body: fmtBody(1, 2, 16000, 24) },
        { id: 'data', body: new Uint8Array(5) },
      ]),
      /less than one sample frame \(6 bytes\)/,
    ],
    [
      'an EXTENSIBLE header of 18 bytes',
      riffFile([
        { id: 'fmt ', body: Uint8Array.of(0xfe, 0xff, ...fmtBody(1, 1, 16000, 16).subarray(2), 0, 0) },
        { id: 'data', body: pcm16(values) },
      ]),
      /EXTENSIBLE "fmt " chunk has 18 bytes/,
    ],
  ];
  for (const [name, bytes, message] of cases) {
    it(`refuses ${name}`, () => {
      expect(refusal(bytes).message).toMatch(message);
    });
  }

  it('refuses an EXTENSIBLE file whose sub-format GUID is not PCM or float', () => {
    const bytes = encodeWav(tone, 16000, { extensible: true });
    bytes[46 + 5] = 0x99; // inside the GUID's fixed tail
    expect(refusal(bytes).message).toMatch(/sub-format is not a standard PCM or float GUID/);
  });

  it('refuses the same files when read through a ByteReader', async () => {
    await expect(readWavLayout(memoryByteReader(new TextEncoder().encode('not a wav')), 'x.wav')).rejects.toThrow(
      /UNSUPPORTED_INPUT: x\.wav: not a RIFF\/WAVE file/,
    );
  });
});
