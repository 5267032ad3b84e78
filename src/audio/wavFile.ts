// WAV (RIFF/WAVE, and RF64 with a streamed size) decoding for the CLI and for ArrayBuffer sources outside a
// browser: 8/16/24/32-bit integer PCM or 32/64-bit float, plain or WAVE_FORMAT_EXTENSIBLE, any rate, any channel
// count (mixed down to mono by averaging the channels). The header is read chunk by chunk through byte requests,
// so the same parser serves a file in memory (`decodeWav`) and a file read in blocks (`readWavLayout` +
// `readWavBlocks`: an hour of audio in bounded memory).
import { SpeechFaceError } from '../errors.ts';

export interface DecodedWav {
  /** Mono samples in [−1, 1] (float files: as stored), `[frames]`. */
  samples: Float32Array;
  sampleRateHz: number;
  /** Channels in the file (mixed down into `samples`). */
  channels: number;
  bitsPerSample: number;
  format: 'pcm' | 'float';
}

/** Where a WAV file's samples are and how they are coded. */
export interface WavLayout {
  format: 'pcm' | 'float';
  sampleRateHz: number;
  channels: number;
  /** Container bits per sample (an EXTENSIBLE file's valid bits are its high bits: read as the container). */
  bitsPerSample: number;
  /** Byte offset of the first sample frame in the file. */
  dataOffset: number;
  /** Bytes of sample data: the data chunk's size, or up to the end of the file (streamed header, cut-off file). */
  dataBytes: number;
  /** Bytes per sample frame (all channels). */
  frameBytes: number;
  /** Whole sample frames in the data (a partial last frame is dropped). */
  frames: number;
}

/** Random access to a file's bytes: `read` returns fewer than `length` bytes only at the end of the file. */
export interface ByteReader {
  /** File size, bytes. */
  readonly size: number;
  read(position: number, length: number): Promise<Uint8Array>;
}

const WAVE_FORMAT_PCM = 1;
const WAVE_FORMAT_IEEE_FLOAT = 3;
const WAVE_FORMAT_EXTENSIBLE = 0xfffe;
/** Bytes 2-15 of the KSDATAFORMAT_SUBTYPE GUIDs (PCM, IEEE_FLOAT): xxxx0000-0000-0010-8000-00AA00389B71. */
const SUBFORMAT_GUID_TAIL = [0x00, 0x00, 0x00, 0x00, 0x10, 0x00, 0x80, 0x00, 0x00, 0xaa, 0x00, 0x38, 0x9b, 0x71];
/** A data size that streaming writers put before they know the length: read to the end of the file. */
const STREAMED_SIZES = new Set([0, 0xffffffff]);
/** Bytes of a fmt chunk the parser reads: the WAVEFORMATEXTENSIBLE structure is 40. */
const FMT_BYTES_READ = 40;

interface ByteRequest {
  position: number;
  length: number;
}

interface Format {
  code: number;
  channels: number;
  rate: number;
  bits: number;
}

/**
 * The header parser: yields the byte ranges it needs, gets their bytes back (fewer at the end of the file) and
 * returns the layout. Throws UNSUPPORTED_INPUT naming the problem; every chunk advances the offset by at least
 * 8 bytes, so any input ends.
 */
function* parseWavLayout(fileBytes: number, label: string): Generator<ByteRequest, WavLayout, Uint8Array> {
  const fail = (problem: string): never => {
    throw new SpeechFaceError('UNSUPPORTED_INPUT', `${label}: ${problem}`);
  };
  if (fileBytes === 0) fail('the file is empty (0 bytes)');
  const riff = yield { position: 0, length: 12 };
  const riffTag = tag(riff, 0);
  if (riff.length < 12 || (riffTag !== 'RIFF' && riffTag !== 'RF64') || tag(riff, 8) !== 'WAVE')
    fail('not a RIFF/WAVE file (it does not start with "RIFF....WAVE"); convert it to WAV first');

  let format: Format | undefined;
  let data: { offset: number; bytes: number } | undefined;
  for (let offset = 12; offset + 8 <= fileBytes;) {
    const header = yield { position: offset, length: 8 };
    if (header.length < 8) break;
    const id = tag(header, 0);
    const size = view(header).getUint32(4, true);
    const body = offset + 8;
    if (id === 'fmt ') {
      if (size < 16) fail(`its "fmt " chunk has ${size} bytes (at least 16 expected)`);
      const fmt = yield { position: body, length: Math.min(size, FMT_BYTES_READ) };
      if (fmt.length < 16) fail('the file ends inside its "fmt " chunk (truncated)');
      format = parseFormat(view(fmt), size, fail);
    } else if (id === 'data') {
      const available = fileBytes - body;
      const bytes = STREAMED_SIZES.has(size) ? available : Math.min(size, available);
      data = { offset: body, bytes };
      if (format) break;
      if (bytes === available)
        fail('it has no "fmt " chunk before its "data" chunk, which runs to the end of the file');
    }
    offset = body + size + (size % 2); // chunks are padded to an even size
  }
  if (!format) return fail('it has no "fmt " chunk (or the file ends before it)');
  if (!data) return fail('it has no "data" chunk (or the file ends before it)');
  const { code, channels, rate, bits } = format;
  if (channels < 1) fail('it declares 0 channels');
  if (rate < 1) fail('it declares a sample rate of 0 Hz');
  const isFloat = code === WAVE_FORMAT_IEEE_FLOAT;
  if (code !== WAVE_FORMAT_PCM && !isFloat)
    fail(`its sample format code is ${code}; speechface reads PCM (1) and IEEE float (3): convert it to PCM WAV`);
  const supported = isFloat ? [32, 64] : [8, 16, 24, 32];
  if (!supported.includes(bits))
    fail(`it has ${bits}-bit ${isFloat ? 'float' : 'PCM'} samples; supported: ${supported.join(', ')}-bit`);
  const frameBytes = (bits / 8) * channels;
  const frames = Math.floor(data.bytes / frameBytes);
  if (frames === 0)
    fail(
      `it holds no audio: its "data" chunk has ${data.bytes} bytes, less than one sample frame (${frameBytes} bytes); ` +
        'the file is empty or was cut off after its header',
    );
  return {
    format: isFloat ? 'float' : 'pcm',
    sampleRateHz: rate,
    channels,
    bitsPerSample: bits,
    dataOffset: data.offset,
    dataBytes: data.bytes,
    frameBytes,
    frames,
  };
}

function parseFormat(fmt: DataView, size: number, fail: (problem: string) => never): Format {
  let code = fmt.getUint16(0, true);
  if (code === WAVE_FORMAT_EXTENSIBLE) {
    if (size < FMT_BYTES_READ || fmt.byteLength < FMT_BYTES_READ)
      fail(`its WAVE_FORMAT_EXTENSIBLE "fmt " chunk has ${size} bytes (${FMT_BYTES_READ} expected)`);
    code = fmt.getUint16(24, true); // the sub-format GUID's first two bytes
    const knownGuid = SUBFORMAT_GUID_TAIL.every((byte, i) => fmt.getUint8(26 + i) === byte);
    if (!knownGuid) fail('its WAVE_FORMAT_EXTENSIBLE sub-format is not a standard PCM or float GUID');
  }
  return { code, channels: fmt.getUint16(2, true), rate: fmt.getUint32(4, true), bits: fmt.getUint16(14, true) };
}

function view(bytes: Uint8Array): DataView {
  return new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
}

function tag(bytes: Uint8Array, offset: number): string {
  return String.fromCharCode(...bytes.subarray(offset, offset + 4));
}

/** The layout of a WAV file held in memory. */
export function wavLayoutOf(bytes: Uint8Array, label = 'the WAV file'): WavLayout {
  const parser = parseWavLayout(bytes.byteLength, label);
  for (let step = parser.next(new Uint8Array(0)); ;) {
    if (step.done) return step.value;
    const { position, length } = step.value;
    step = parser.next(bytes.subarray(position, position + length));
  }
}

/** The layout of a WAV file read through `reader` (only its header chunks are read). */
export async function readWavLayout(reader: ByteReader, label = 'the WAV file'): Promise<WavLayout> {
  const parser = parseWavLayout(reader.size, label);
  for (let step = parser.next(new Uint8Array(0)); ;) {
    if (step.done) return step.value;
    const { position, length } = step.value;
    step = parser.next(await reader.read(position, length));
  }
}

/**
 * Mono samples `[floor(bytes.length / frameBytes)]` of the whole sample frames in `bytes`, which start at a
 * frame boundary of the data: channels averaged, integers scaled by 2^(bits−1), floats as stored.
 */
export function decodeWavFrames(bytes: Uint8Array, layout: WavLayout): Float32Array {
  const { channels, frameBytes } = layout;
  const data = view(bytes);
  const bytesPerSample = layout.bitsPerSample / 8;
  const frames = Math.floor(bytes.byteLength / frameBytes);
  const samples = new Float32Array(frames);
  const read = sampleReader(data, layout.bitsPerSample, layout.format === 'float');
  for (let frame = 0; frame < frames; frame += 1) {
    let sum = 0;
    const start = frame * frameBytes;
    for (let channel = 0; channel < channels; channel += 1) sum += read(start + channel * bytesPerSample);
    samples[frame] = sum / channels;
  }
  return samples;
}

/** Decodes a WAV file held in memory; throws UNSUPPORTED_INPUT naming what is wrong with it. */
export function decodeWav(bytes: ArrayBuffer | Uint8Array, label = 'the WAV file'): DecodedWav {
  const array = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  const layout = wavLayoutOf(array, label);
  const data = array.subarray(layout.dataOffset, layout.dataOffset + layout.frames * layout.frameBytes);
  return {
    samples: decodeWavFrames(data, layout),
    sampleRateHz: layout.sampleRateHz,
    channels: layout.channels,
    bitsPerSample: layout.bitsPerSample,
    format: layout.format,
  };
}

/** Mono blocks of at most `framesPerBlock` samples, in order, read from the file as they are needed. */
export async function* readWavBlocks(
  reader: ByteReader,
  layout: WavLayout,
  framesPerBlock = 1 << 16,
): AsyncGenerator<Float32Array> {
  for (let frame = 0; frame < layout.frames; frame += framesPerBlock) {
    const frames = Math.min(framesPerBlock, layout.frames - frame);
    const bytes = await reader.read(layout.dataOffset + frame * layout.frameBytes, frames * layout.frameBytes);
    const samples = decodeWavFrames(bytes, layout);
    if (samples.length === 0) return; // the file shrank while it was read
    yield samples;
  }
}

/** A ByteReader over bytes in memory. */
export function memoryByteReader(bytes: Uint8Array): ByteReader {
  return { size: bytes.byteLength, read: async (position, length) => bytes.subarray(position, position + length) };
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

export interface EncodeWavOptions {
  /** Interleaved channels in `samples` (default 1). */
  channels?: number;
  /** Integer PCM bits, or −32 / −64 for float (default 16). */
  bitsPerSample?: 8 | 16 | 24 | 32 | -32 | -64;
  /** Write a WAVE_FORMAT_EXTENSIBLE "fmt " chunk (40 bytes) with the PCM or float sub-format GUID. */
  extensible?: boolean;
}

/** Encodes mono or interleaved samples `[frames · channels]` as a WAV file (tests, fixtures). */
export function encodeWav(
  samples: Float32Array,
  sampleRateHz: number,
  { channels = 1, bitsPerSample = 16, extensible = false }: EncodeWavOptions = {},
): Uint8Array {
  const isFloat = bitsPerSample < 0;
  const bits = Math.abs(bitsPerSample);
  const bytes = bits / 8;
  const fmtBytes = extensible ? 40 : 16;
  const dataOffset = 12 + 8 + fmtBytes + 8;
  const buffer = new ArrayBuffer(dataOffset + samples.length * bytes);
  const view = new DataView(buffer);
  const writeTag = (offset: number, text: string): void => {
    for (let i = 0; i < 4; i += 1) view.setUint8(offset + i, text.charCodeAt(i));
  };
  const code = isFloat ? WAVE_FORMAT_IEEE_FLOAT : WAVE_FORMAT_PCM;
  writeTag(0, 'RIFF');
  view.setUint32(4, buffer.byteLength - 8, true);
  writeTag(8, 'WAVE');
  writeTag(12, 'fmt ');
  view.setUint32(16, fmtBytes, true);
  view.setUint16(20, extensible ? WAVE_FORMAT_EXTENSIBLE : code, true);
  view.setUint16(22, channels, true);
  view.setUint32(24, sampleRateHz, true);
  view.setUint32(28, sampleRateHz * channels * bytes, true);
  view.setUint16(32, channels * bytes, true);
  view.setUint16(34, bits, true);
  if (extensible) {
    view.setUint16(36, 22, true); // cbSize
    view.setUint16(38, bits, true); // valid bits
    view.setUint32(40, 0, true); // channel mask: unspecified
    view.setUint16(44, code, true);
    SUBFORMAT_GUID_TAIL.forEach((byte, i) => view.setUint8(46 + i, byte));
  }
  writeTag(dataOffset - 8, 'data');
  view.setUint32(dataOffset - 4, samples.length * bytes, true);
  for (let i = 0; i < samples.length; i += 1) {
    const x = Math.max(-1, Math.min(1, samples[i]!));
    const offset = dataOffset + i * bytes;
    if (isFloat && bits === 32) view.setFloat32(offset, samples[i]!, true);
    else if (isFloat) view.setFloat64(offset, samples[i]!, true);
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
