// Audio for the demo's browser tests, made from the shipped samples (public/samples/, see scripts/samples/):
// a speech WAV framed by long silences, so a test can see the mouth rise in speech and rest in silence.
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { REPOSITORY_ROOT } from './browser.ts';

export const SPEECH_SAMPLE = join(REPOSITORY_ROOT, 'public/samples/espeak-en-us.wav');

export interface Pcm16 {
  sampleRateHz: number;
  /** [samples], mono. */
  samples: Int16Array;
}

/** Reads a mono 16-bit PCM WAV (what scripts/samples/make-samples.sh writes). */
export function readPcm16Wav(path: string): Pcm16 {
  const bytes = readFileSync(path);
  if (bytes.toString('ascii', 0, 4) !== 'RIFF' || bytes.toString('ascii', 8, 12) !== 'WAVE')
    throw new Error(`${path} is not a RIFF/WAVE file`);
  let offset = 12;
  let sampleRateHz = 0;
  while (offset + 8 <= bytes.length) {
    const id = bytes.toString('ascii', offset, offset + 4);
    const size = bytes.readUInt32LE(offset + 4);
    const body = offset + 8;
    if (id === 'fmt ') {
      const format = bytes.readUInt16LE(body);
      const channels = bytes.readUInt16LE(body + 2);
      const bits = bytes.readUInt16LE(body + 14);
      if (format !== 1 || channels !== 1 || bits !== 16)
        throw new Error(`${path}: need mono 16-bit PCM, got format ${format}, ${channels} channels, ${bits} bits`);
      sampleRateHz = bytes.readUInt32LE(body + 4);
    } else if (id === 'data') {
      if (!sampleRateHz) throw new Error(`${path}: data chunk before fmt chunk`);
      const copy = new Uint8Array(bytes.subarray(body, body + size));
      return { sampleRateHz, samples: new Int16Array(copy.buffer, 0, Math.floor(size / 2)) };
    }
    offset = body + size + (size % 2);
  }
  throw new Error(`${path} has no data chunk`);
}

export function encodePcm16Wav({ sampleRateHz, samples }: Pcm16): Buffer {
  const header = Buffer.alloc(44);
  header.write('RIFF', 0, 'ascii');
  header.writeUInt32LE(36 + samples.byteLength, 4);
  header.write('WAVEfmt ', 8, 'ascii');
  header.writeUInt32LE(16, 16);
  header.writeUInt16LE(1, 20); // PCM
  header.writeUInt16LE(1, 22); // mono
  header.writeUInt32LE(sampleRateHz, 24);
  header.writeUInt32LE(sampleRateHz * 2, 28); // bytes per second
  header.writeUInt16LE(2, 32); // bytes per frame
  header.writeUInt16LE(16, 34);
  header.write('data', 36, 'ascii');
  header.writeUInt32LE(samples.byteLength, 40);
  return Buffer.concat([header, Buffer.from(samples.buffer, samples.byteOffset, samples.byteLength)]);
}

/**
 * Writes `silenceSeconds` of silence, the speech sample, and `silenceSeconds` of silence again into a temporary WAV;
 * returns its path and the speech's duration in seconds.
 */
export function speechBetweenSilences(
  silenceSeconds: number,
  speechPath = SPEECH_SAMPLE,
): {
  path: string;
  speechSeconds: number;
  totalSeconds: number;
} {
  const speech = readPcm16Wav(speechPath);
  const silence = Math.round(silenceSeconds * speech.sampleRateHz);
  const samples = new Int16Array(silence * 2 + speech.samples.length);
  samples.set(speech.samples, silence);
  const path = join(mkdtempSync(join(tmpdir(), 'speechface-wav-')), 'speech-between-silences.wav');
  writeFileSync(path, encodePcm16Wav({ sampleRateHz: speech.sampleRateHz, samples }));
  return {
    path,
    speechSeconds: speech.samples.length / speech.sampleRateHz,
    totalSeconds: samples.length / speech.sampleRateHz,
  };
}
