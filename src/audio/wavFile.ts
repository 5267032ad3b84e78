// WAV (RIFF/WAVE) decoding for the CLI and for ArrayBuffer sources outside a browser: 8/16/24/32-bit integer PCM
// or 32/64-bit float, any rate, any channel count (mixed down to mono by averaging the channels).
import { SpeechFaceError } from '../errors.ts';

export interface DecodedWav {
  /** Mono samples in [−1, 1], `[frames]`. */
  samples: Float32Array;
  sampleRateHz: number;
  /** Channels in the file (mixed down into `samples`). */
  channels: number;
  bitsPerSample: number;
  format: 'pcm' | 'float';
}

const WAVE_FORMAT_PCM = 1;
const WAVE_FORMAT_IEEE_FLOAT = 3;
const WAVE_FORMAT_EXTENSIBLE = 0xfffe;

/** Decodes a WAV file; throws UNSUPPORTED_INPUT naming what is wrong with it. */
export function decodeWav(bytes: ArrayBuffer | Uint8Array, label = 'the WAV file'): DecodedWav {
  const view =
    bytes instanceof Uint8Array ? new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength) : new DataView(bytes);
  const fail = (problem: string): never => {
    throw new SpeechFaceError('UNSUPPORTED_INPUT', `${label}: ${problem}`);
  };
  const tag = (offset: number): string =>
    String.fromCharCode(
      view.getUint8(offset),
      view.getUint8(offset + 1),
      view.getUint8(offset + 2),
      view.getUint8(offset + 3),
    );
  if (view.byteLength < 12 || tag(0) !== 'RIFF' || tag(8) !== 'WAVE') fail('not a RIFF/WAVE file');

  let format: { code: number; channels: number; rate: number; bits: number; blockAlign: number } | undefined;
  let data: { offset: number; length: number } | undefined;
  for (let offset = 12; offset + 8 <= view.byteLength;) {
    const id = tag(offset);
    const size = view.getUint32(offset + 4, true);
    const body = offset + 8;
    if (id === 'fmt ') {
      if (size < 16) fail(`its "fmt " chunk has ${size} bytes (at least 16 expected)`);
      let code = view.getUint16(body, true);
      if (code === WAVE_FORMAT_EXTENSIBLE && size >= 26) code = view.getUint16(body + 24, true); // sub-format GUID
      format = {
        code,
        channels: view.getUint16(body + 2, true),
        rate: view.getUint32(body + 4, true),
        blockAlign: view.getUint16(body + 12, true),
        bits: view.getUint16(body + 14, true),
      };
    } else if (id === 'data') {
      // A streamed WAV may state 0 or 0xFFFFFFFF: take what the file holds.
      data = { offset: body, length: Math.min(size === 0 ? Infinity : size, view.byteLength - body) };
      if (format) break;
    }
    offset = body + size + (size % 2);
  }
  if (!format) return fail('it has no "fmt " chunk');
  if (!data) return fail('it has no "data" chunk');
  const { code, channels, rate, bits } = format;
  if (channels < 1) fail('it declares 0 channels');
  if (!(rate > 0)) fail('it declares a sample rate of 0 Hz');
  const isFloat = code === WAVE_FORMAT_IEEE_FLOAT;
  if (code !== WAVE_FORMAT_PCM && !isFloat)
    fail(`its sample format code is ${code}; speechface reads PCM (1) and IEEE float (3)`);
  const supported = isFloat ? [32, 64] : [8, 16, 24, 32];
  if (!supported.includes(bits))
    fail(`it has ${bits}-bit ${isFloat ? 'float' : 'PCM'} samples; supported: ${supported.join(', ')}-bit`);
  const bytesPerSample = bits / 8;
  const frameBytes = bytesPerSample * channels;
  const frames = Math.floor(data.length / frameBytes);
  const samples = new Float32Array(frames);
  const read = sampleReader(view, bits, isFloat);
  for (let frame = 0; frame < frames; frame += 1) {
    let sum = 0;
    const start = data.offset + frame * frameBytes;
    for (let channel = 0; channel < channels; channel += 1) sum += read(start + channel * bytesPerSample);
    samples[frame] = sum / channels;
  }
  return { samples, sampleRateHz: rate, channels, bitsPerSample: bits, format: isFloat ? 'float' : 'pcm' };
}

function sampleReader(view: DataView, bits: number, isFloat: boolean): (offset: number) => number {
  if (isFloat) return bits === 32 ? (o) => view.getFloat32(o, true) : (o) => view.getFloat64(o, true);
  switch (bits) {
    case 8:
      return (o) => (view.getUint8(o) - 128) / 128; // 8-bit WAV is unsigned
    case 16:
      return (o) => view.getInt16(o, true) / 32768;
    case 24:
      return (o) =>
        ((view.getUint8(o + 2) << 24) | (view.getUint8(o + 1) << 16) | (view.getUint8(o) << 8)) / 2147483648;
    default:
      return (o) => view.getInt32(o, true) / 2147483648;
  }
}

/** Encodes mono or interleaved samples as a WAV file (tests, fixtures): 16-bit PCM or 32-bit float. */
export function encodeWav(
  samples: Float32Array,
  sampleRateHz: number,
  { channels = 1, bitsPerSample = 16 }: { channels?: number; bitsPerSample?: 8 | 16 | 24 | 32 | -32 } = {},
): Uint8Array {
  const isFloat = bitsPerSample === -32;
  const bits = Math.abs(bitsPerSample);
  const bytes = bits / 8;
  const buffer = new ArrayBuffer(44 + samples.length * bytes);
  const view = new DataView(buffer);
  const writeTag = (offset: number, text: string): void => {
    for (let i = 0; i < 4; i += 1) view.setUint8(offset + i, text.charCodeAt(i));
  };
  writeTag(0, 'RIFF');
  view.setUint32(4, 36 + samples.length * bytes, true);
  writeTag(8, 'WAVE');
  writeTag(12, 'fmt ');
  view.setUint32(16, 16, true);
  view.setUint16(20, isFloat ? WAVE_FORMAT_IEEE_FLOAT : WAVE_FORMAT_PCM, true);
  view.setUint16(22, channels, true);
  view.setUint32(24, sampleRateHz, true);
  view.setUint32(28, sampleRateHz * channels * bytes, true);
  view.setUint16(32, channels * bytes, true);
  view.setUint16(34, bits, true);
  writeTag(36, 'data');
  view.setUint32(40, samples.length * bytes, true);
  for (let i = 0; i < samples.length; i += 1) {
    const x = Math.max(-1, Math.min(1, samples[i]!));
    const offset = 44 + i * bytes;
    if (isFloat) view.setFloat32(offset, samples[i]!, true);
    else if (bits === 8) view.setUint8(offset, Math.round(x * 127) + 128);
    else if (bits === 16) view.setInt16(offset, Math.round(x * 32767), true);
    else if (bits === 24) {
      const value = Math.round(x * 8388607);
      view.setUint8(offset, value & 0xff);
      view.setUint8(offset + 1, (value >> 8) & 0xff);
      view.setUint8(offset + 2, (value >> 16) & 0xff);
    } else view.setInt32(offset, Math.round(x * 2147483647), true);
  }
  return new Uint8Array(buffer);
}
