import { describe, expect, it } from 'vitest';
import { SpeechFaceError } from '../../../src/errors.ts';
import { checkSpeakInput } from '../../../src/element/speakInput.ts';

function speakError(audio: unknown): SpeechFaceError {
  try {
    checkSpeakInput(audio);
  } catch (error) {
    if (error instanceof SpeechFaceError) return error;
    throw error;
  }
  throw new Error(`checkSpeakInput accepted ${String(audio)}`);
}

describe('speak() input', () => {
  it('passes URLs, Blobs and ArrayBuffers through unchanged', () => {
    const bytes = new ArrayBuffer(8);
    const blob = new Blob([bytes], { type: 'audio/wav' });
    const url = new URL('https://example.invalid/hello.wav');
    expect(checkSpeakInput(' /hello.wav ')).toBe('/hello.wav');
    expect(checkSpeakInput(url)).toBe(url);
    expect(checkSpeakInput(blob)).toBe(blob);
    expect(checkSpeakInput(bytes)).toBe(bytes);
  });

  it('rejects a number with UNSUPPORTED_INPUT naming what it takes', () => {
    const error = speakError(42);
    expect(error.code).toBe('UNSUPPORTED_INPUT');
    expect(error.message).toContain('number 42');
    expect(error.message).toContain('URL string, URL, Blob, ArrayBuffer or AudioBuffer');
  });

  it('points raw samples to the TTS queue', () => {
    const error = speakError(new Float32Array(16));
    expect(error.code).toBe('UNSUPPORTED_INPUT');
    expect(error.message).toContain('Float32Array');
    expect(error.message).toContain('el.tts.append(samples, sampleRateHz)');
  });

  it('rejects nothing, null, an empty string and plain objects', () => {
    for (const audio of [undefined, null, '', '  ', {}, [1, 2]])
      expect(speakError(audio).code).toBe('UNSUPPORTED_INPUT');
  });
});
