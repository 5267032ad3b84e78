// bufferSource's decoding step on what a user may hand it, with a stand-in decodeAudioData: what the browser cannot
// decode and what is not audio at all are UNSUPPORTED_INPUT; the mixdown of many channels is finite-preserving and
// clipped to full scale.
import { describe, expect, it } from 'vitest';
import { decodeBufferAudio, monoSamples } from '../../../src/audio/decodeAudio.ts';
import { isSpeechFaceError } from '../../../src/errors.ts';

const refusingContext = {
  decodeAudioData: async () => {
    throw new DOMException('Unable to decode audio data', 'EncodingError');
  },
} as unknown as BaseAudioContext;

function fakeBuffer(channels: Float32Array[]): AudioBuffer {
  return {
    length: channels[0]!.length,
    numberOfChannels: channels.length,
    getChannelData: (c: number) => channels[c]!,
  } as unknown as AudioBuffer;
}

describe('decoding a bufferSource', () => {
  for (const [what, audio] of [
    ['empty bytes', new ArrayBuffer(0)],
    ['text bytes', new TextEncoder().encode('not audio').buffer],
    ['a Blob of zeros', new Blob([new Uint8Array(100)])],
  ] as const) {
    it(`refuses ${what} the browser cannot decode with UNSUPPORTED_INPUT`, async () => {
      const error = await decodeBufferAudio(refusingContext, audio).catch((caught: unknown) => caught);
      expect(isSpeechFaceError(error, 'UNSUPPORTED_INPUT')).toBe(true);
      expect((error as Error).message).toMatch(/the browser could not decode the audio \(EncodingError/);
    });
  }

  it('refuses a value that is not audio, naming what it takes', async () => {
    const error = await decodeBufferAudio(refusingContext, 42 as unknown as ArrayBuffer).catch(
      (caught: unknown) => caught,
    );
    expect(isSpeechFaceError(error, 'UNSUPPORTED_INPUT')).toBe(true);
    expect((error as Error).message).toMatch(/takes an AudioBuffer, ArrayBuffer, Uint8Array, Blob or URL/);
  });

  it('decodes a Uint8Array of encoded bytes as its own bytes only, not the rest of its buffer', async () => {
    const file = new Uint8Array([9, 9, 1, 2, 3, 9]);
    let given: number[] = [];
    const context = {
      decodeAudioData: async (bytes: ArrayBuffer) => {
        given = Array.from(new Uint8Array(bytes));
        return fakeBuffer([new Float32Array(1)]);
      },
    } as unknown as BaseAudioContext;
    await decodeBufferAudio(context, file.subarray(2, 5));
    expect(given).toEqual([1, 2, 3]);
    expect(Array.from(file)).toEqual([9, 9, 1, 2, 3, 9]); // the caller's bytes are not detached
  });

  it('refuses a Float32Array with UNSUPPORTED_INPUT naming the fix for PCM samples', async () => {
    const error = await decodeBufferAudio(refusingContext, new Float32Array(8) as unknown as Uint8Array).catch(
      (caught: unknown) => caught,
    );
    expect(isSpeechFaceError(error, 'UNSUPPORTED_INPUT')).toBe(true);
    expect((error as Error).message).toMatch(/got a Float32Array.*make an AudioBuffer.*or use pushSource/);
  });

  it('mixes 8 channels to their average, clipped to full scale', () => {
    const channels = Array.from({ length: 8 }, (_, c) => Float32Array.of(c / 8, 1.5, -0.25));
    const mono = monoSamples(fakeBuffer(channels));
    expect(Array.from(mono)).toEqual([Math.fround(3.5 / 8), 1, -0.25]);
  });
});
