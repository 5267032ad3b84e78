// What `speak(audio)` accepts, checked before anything loads: a URL (string or URL), a Blob, an ArrayBuffer or an
// AudioBuffer. Anything else is UNSUPPORTED_INPUT naming what came and what it takes.
import type { BufferAudio } from '../audio/decodeAudio.ts';
import { SpeechFaceError } from '../errors.ts';

/** Describes a value for an error message: `number 42`, `Float32Array`, `null`. */
function describe(value: unknown): string {
  if (value === null) return 'null';
  if (typeof value === 'object') return (value as object).constructor?.name ?? 'an object';
  if (typeof value === 'string') return `an empty string`;
  return `${typeof value} ${String(value)}`;
}

/** `audio` as a bufferSource input, or UNSUPPORTED_INPUT. */
export function checkSpeakInput(audio: unknown): BufferAudio {
  if (typeof audio === 'string' && audio.trim() !== '') return audio.trim();
  if (typeof URL !== 'undefined' && audio instanceof URL) return audio;
  if (typeof Blob !== 'undefined' && audio instanceof Blob) return audio;
  if (audio instanceof ArrayBuffer) return audio;
  if (typeof AudioBuffer !== 'undefined' && audio instanceof AudioBuffer) return audio;
  const view = ArrayBuffer.isView(audio)
    ? ' (for raw samples use el.tts.append(samples, sampleRateHz); for file bytes pass view.buffer)'
    : '';
  throw new SpeechFaceError(
    'UNSUPPORTED_INPUT',
    `speak() takes a URL string, URL, Blob, ArrayBuffer or AudioBuffer, got ${describe(audio)}${view}`,
  );
}
