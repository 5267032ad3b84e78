import { describe, expect, it } from 'vitest';
import { decodeWav, encodeWav } from '../../../src/audio/wavFile.ts';

const tone = Float32Array.from({ length: 480 }, (_, i) => 0.8 * Math.sin(i / 7));

describe('WAV decoding', () => {
  // Encoding scales by 2^(b−1) − 1, decoding by 2^(b−1) (the usual conventions): error ≤ 1.5 LSB.
  for (const [bits, tolerance] of [
    [8, 1.5 / 128],
    [16, 1.5 / 32768],
    [24, 1e-6],
    [32, 1e-6],
    [-32, 1e-7],
  ] as const) {
    it(`reads ${bits === -32 ? '32-bit float' : `${bits}-bit PCM`} back to the samples written`, () => {
      const decoded = decodeWav(encodeWav(tone, 22050, { bitsPerSample: bits }));
      expect(decoded.sampleRateHz).toBe(22050);
      expect(decoded.samples.length).toBe(tone.length);
      decoded.samples.forEach((value, i) => expect(Math.abs(value - tone[i]!)).toBeLessThan(tolerance));
    });
  }

  it('mixes stereo down to mono by averaging the channels', () => {
    const interleaved = Float32Array.from([0.5, -0.5, 0.25, 0.75]); // frames (0.5, −0.5), (0.25, 0.75)
    const decoded = decodeWav(encodeWav(interleaved, 8000, { channels: 2, bitsPerSample: -32 }));
    expect(decoded.channels).toBe(2);
    expect(Array.from(decoded.samples)).toEqual([0, 0.5]);
  });

  it('refuses a file that is not WAV, naming it', () => {
    expect(() => decodeWav(new TextEncoder().encode('ID3 mp3 data here'), 'song.mp3')).toThrow(
      /UNSUPPORTED_INPUT: song.mp3: not a RIFF\/WAVE file/,
    );
  });

  it('refuses compressed WAV formats with the format code', () => {
    const bytes = encodeWav(tone, 8000);
    new DataView(bytes.buffer).setUint16(20, 0x55, true); // MPEG layer 3 in a WAV
    expect(() => decodeWav(bytes)).toThrow(/sample format code is 85/);
  });
});
