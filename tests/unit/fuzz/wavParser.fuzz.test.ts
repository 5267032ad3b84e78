// Property-based tests of the WAV parser (fast-check, fixed seeds): every format, channel count and rate encodes
// and decodes back; any bytes at all either decode or fail with UNSUPPORTED_INPUT, and never hang.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { decodeWav, encodeWav, memoryByteReader, readWavLayout } from '../../../src/audio/wavFile.ts';
import { isSpeechFaceError } from '../../../src/errors.ts';

const BITS = [8, 16, 24, 32, -32, -64] as const;
/** Worst |decoded − written| per format: 1.5 LSB for integers (scale 2^(b−1) − 1 in, 2^(b−1) out), float32 rounding. */
const TOLERANCE: Record<(typeof BITS)[number], number> = {
  8: 1.5 / 128,
  16: 1.5 / 32768,
  24: 1e-6,
  32: 1e-6,
  [-32]: 1e-7,
  [-64]: 1e-7,
};

const wavSpec = fc.record({
  bits: fc.constantFrom(...BITS),
  extensible: fc.boolean(),
  channels: fc.integer({ min: 1, max: 8 }),
  rateHz: fc.integer({ min: 8000, max: 96000 }),
  frames: fc.integer({ min: 1, max: 120 }),
});

/** Decoding that must either succeed or throw UNSUPPORTED_INPUT; anything else fails the property. */
function decodeOrRefuse(bytes: Uint8Array): ReturnType<typeof decodeWav> | undefined {
  try {
    return decodeWav(bytes, 'fuzz.wav');
  } catch (error) {
    if (!isSpeechFaceError(error, 'UNSUPPORTED_INPUT')) throw error;
    expect(error.message).toMatch(/^UNSUPPORTED_INPUT: fuzz\.wav: .+ Fix: /);
    return undefined;
  }
}

describe('WAV parser properties', () => {
  it('decodes what encodeWav writes, for every format, 1-8 channels and 8-96 kHz, to the channel average', () => {
    const property = fc.property(
      wavSpec.chain((spec) =>
        fc.tuple(
          fc.constant(spec),
          fc.float32Array({
            minLength: spec.frames * spec.channels,
            maxLength: spec.frames * spec.channels,
            min: -1,
            max: 1,
            noNaN: true,
          }),
        ),
      ),
      ([{ bits, extensible, channels, rateHz, frames }, interleaved]) => {
        const decoded = decodeWav(encodeWav(interleaved, rateHz, { bitsPerSample: bits, channels, extensible }));
        expect(decoded.sampleRateHz).toBe(rateHz);
        expect(decoded.channels).toBe(channels);
        expect(decoded.format).toBe(bits < 0 ? 'float' : 'pcm');
        expect(decoded.samples.length).toBe(frames);
        for (let frame = 0; frame < frames; frame += 1) {
          let sum = 0;
          for (let c = 0; c < channels; c += 1) sum += interleaved[frame * channels + c]!;
          expect(Math.abs(decoded.samples[frame]! - sum / channels)).toBeLessThanOrEqual(TOLERANCE[bits]);
        }
      },
    );
    fc.assert(property, { seed: 20261215, numRuns: 300 });
  });

  it('answers arbitrary bytes with samples or UNSUPPORTED_INPUT', () => {
    fc.assert(
      fc.property(fc.uint8Array({ maxLength: 200 }), (bytes) => {
        decodeOrRefuse(bytes);
      }),
      { seed: 1, numRuns: 2000 },
    );
  });

  it('answers RIFF/WAVE files with random chunks, sizes and fmt fields with samples or UNSUPPORTED_INPUT', () => {
    const chunk = fc.record({
      id: fc.constantFrom('fmt ', 'data', 'LIST', 'fact', 'ds64', 'junk'),
      size: fc.oneof(fc.constantFrom(0, 1, 15, 16, 18, 40, 0xffffffff, 0x7fffffff), fc.integer({ min: 0, max: 96 })),
      body: fc.uint8Array({ maxLength: 96 }),
      fmt: fc.record({
        code: fc.constantFrom(0, 1, 2, 3, 0xfffe, 0x55),
        channels: fc.integer({ min: 0, max: 9 }),
        rate: fc.constantFrom(0, 1, 8000, 44100, 96000, 0xffffffff),
        bits: fc.constantFrom(0, 4, 8, 12, 16, 24, 32, 64),
      }),
    });
    fc.assert(
      fc.property(fc.array(chunk, { maxLength: 6 }), fc.constantFrom('RIFF', 'RF64'), (chunks, form) => {
        const parts: number[] = [...form].map((c) => c.charCodeAt(0));
        parts.push(0, 0, 0, 0, ...[...'WAVE'].map((c) => c.charCodeAt(0)));
        for (const { id, size, body, fmt } of chunks) {
          const head = new DataView(new ArrayBuffer(8 + 16));
          [...id].forEach((c, i) => head.setUint8(i, c.charCodeAt(0)));
          head.setUint32(4, size, true);
          head.setUint16(8, fmt.code, true);
          head.setUint16(10, fmt.channels, true);
          head.setUint32(12, fmt.rate, true);
          head.setUint16(22, fmt.bits, true);
          parts.push(...new Uint8Array(head.buffer, 0, id === 'fmt ' ? 24 : 8), ...body);
        }
        const decoded = decodeOrRefuse(Uint8Array.from(parts));
        if (decoded) {
          expect(decoded.samples.length).toBeGreaterThan(0);
          expect(decoded.sampleRateHz).toBeGreaterThan(0);
        }
      }),
      { seed: 2, numRuns: 3000 },
    );
  });

  // The bounded fuzz run of the suite: valid files of every kind, bytes overwritten and cut at random.
  it('answers valid WAV files with random bytes overwritten and cut short with samples or UNSUPPORTED_INPUT', async () => {
    const mutated = wavSpec.chain((spec) =>
      fc.record({
        bytes: fc.constant(
          encodeWav(new Float32Array(spec.frames * spec.channels).fill(0.25), spec.rateHz, {
            bitsPerSample: spec.bits,
            channels: spec.channels,
            extensible: spec.extensible,
          }),
        ),
        edits: fc.array(fc.tuple(fc.nat({ max: 80 }), fc.integer({ min: 0, max: 255 })), { maxLength: 6 }),
        keep: fc.double({ min: 0, max: 1, noNaN: true }),
      }),
    );
    let decodedCount = 0;
    let refusedCount = 0;
    await fc.assert(
      fc.asyncProperty(mutated, async ({ bytes, edits, keep }) => {
        const file = bytes.slice(0, Math.ceil(bytes.length * keep));
        for (const [position, value] of edits) if (position < file.length) file[position] = value;
        const decoded = decodeOrRefuse(file);
        if (decoded) decodedCount += 1;
        else refusedCount += 1;
        // The block reader parses the same header: it agrees with the in-memory decoder.
        const layout = await readWavLayout(memoryByteReader(file), 'fuzz.wav').catch((error: unknown) => {
          if (!isSpeechFaceError(error, 'UNSUPPORTED_INPUT')) throw error;
          return undefined;
        });
        expect(layout === undefined).toBe(decoded === undefined);
      }),
      { seed: 3, numRuns: 10_000 },
    );
    // Both outcomes occur: the mutations reach past the header check.
    expect(decodedCount).toBeGreaterThan(100);
    expect(refusedCount).toBeGreaterThan(100);
  });
});
