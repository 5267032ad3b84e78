// Builds RIFF/WAVE files chunk by chunk for the parser's tests: any chunk order, odd sizes, lying size fields.

export interface RiffChunk {
  id: string;
  body: Uint8Array;
  /** Size written in the chunk header (default: the body's length); the body is written whatever this says. */
  declaredSize?: number;
}

/** A RIFF file: "RIFF" size "WAVE", then each chunk padded to an even length (unless `pad` is false). */
export function riffFile(chunks: readonly RiffChunk[], options: { riffSize?: number; pad?: boolean } = {}): Uint8Array {
  const pad = options.pad ?? true;
  const parts: number[] = [...ascii('RIFF'), 0, 0, 0, 0, ...ascii('WAVE')];
  for (const chunk of chunks) {
    parts.push(...ascii(chunk.id), ...uint32(chunk.declaredSize ?? chunk.body.length), ...chunk.body);
    if (pad && chunk.body.length % 2 === 1) parts.push(0);
  }
  const bytes = Uint8Array.from(parts);
  new DataView(bytes.buffer).setUint32(4, options.riffSize ?? bytes.length - 8, true);
  return bytes;
}

/** The 16-byte PCM/float "fmt " body. */
export function fmtBody(code: number, channels: number, rateHz: number, bits: number): Uint8Array {
  const body = new Uint8Array(16);
  const view = new DataView(body.buffer);
  view.setUint16(0, code, true);
  view.setUint16(2, channels, true);
  view.setUint32(4, rateHz, true);
  view.setUint32(8, (rateHz * channels * bits) / 8, true);
  view.setUint16(12, (channels * bits) / 8, true);
  view.setUint16(14, bits, true);
  return body;
}

/** 16-bit little-endian PCM bytes of integer sample values. */
export function pcm16(values: readonly number[]): Uint8Array {
  const bytes = new Uint8Array(values.length * 2);
  values.forEach((value, i) => new DataView(bytes.buffer).setInt16(2 * i, value, true));
  return bytes;
}

export function ascii(text: string): number[] {
  return Array.from(text, (character) => character.charCodeAt(0));
}

function uint32(value: number): number[] {
  return [value & 0xff, (value >>> 8) & 0xff, (value >>> 16) & 0xff, (value >>> 24) & 0xff];
}
