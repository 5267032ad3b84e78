// Compressed audio and the audio of video files through ffmpeg (when it is on PATH): ffprobe tells the sample rate,
// then ffmpeg decodes the first audio stream to mono 32-bit float PCM at that rate on a pipe, read block by block as
// it is analysed (bounded memory: the pipe holds back ffmpeg while the model works).
import { SpeechFaceError } from '../errors.ts';

/** A started process, as `CliIo.runProcess` gives it (bin/nodeIo.mjs: node:child_process). */
export interface RunningProcess {
  /** Its standard output, chunk by chunk. */
  readonly stdout: AsyncIterable<Uint8Array>;
  /** Its exit code and the end of its standard error; rejects when it could not start (`code` 'ENOENT': not found). */
  readonly exited: Promise<{ exitCode: number | null; stderr: string }>;
  kill(): void;
}

export type RunProcess = (command: string, args: readonly string[]) => RunningProcess;

export interface DecodedStream {
  sampleRateHz: number;
  /** From the container; undefined when it does not say. */
  seconds: number | undefined;
  /** Mono samples in [-1, 1]. */
  blocks: AsyncIterable<Float32Array>;
  close(): Promise<void>;
}

const INSTALL_FFMPEG =
  'install ffmpeg so that it is on PATH (Debian/Ubuntu: apt install ffmpeg; macOS: brew install ffmpeg; Windows: winget install ffmpeg), or convert the file to WAV';

/** The typed error for a file that only ffmpeg could read, where there is no ffmpeg. */
export function noDecoderError(path: string, format: string, cause?: unknown): SpeechFaceError {
  return new SpeechFaceError(
    'UNSUPPORTED_INPUT',
    `${path} is ${format}, which speechface reads through ffmpeg, and ffmpeg was not found; ${INSTALL_FFMPEG}`,
    { cause },
  );
}

function concatBytes(parts: readonly Uint8Array[]): Uint8Array {
  const joined = new Uint8Array(parts.reduce((length, part) => length + part.length, 0));
  let offset = 0;
  for (const part of parts) joined.set(part, (offset += part.length) - part.length);
  return joined;
}

const lastLine = (text: string): string => text.trim().split('\n').pop()?.trim() || 'no message';

async function collect(process: RunningProcess): Promise<{ text: string; exitCode: number | null; stderr: string }> {
  const chunks: Uint8Array[] = [];
  for await (const chunk of process.stdout) chunks.push(chunk);
  const { exitCode, stderr } = await process.exited;
  return { text: new TextDecoder().decode(concatBytes(chunks)), exitCode, stderr };
}

/** Bytes on a pipe → Float32Array blocks; a float split across chunks waits for its other bytes. */
async function* floatBlocks(chunks: AsyncIterable<Uint8Array>): AsyncGenerator<Float32Array> {
  let carry = new Uint8Array(0);
  for await (const chunk of chunks) {
    const bytes = carry.length ? concatBytes([carry, chunk]) : chunk;
    const whole = bytes.length - (bytes.length % 4);
    if (whole > 0) {
      const block = new Float32Array(whole / 4);
      new Uint8Array(block.buffer).set(bytes.subarray(0, whole)); // copy: the chunk's offset may not be aligned
      // Lossy decoders overshoot full scale a little on loud masters; the analysis takes [-1, 1].
      for (let i = 0; i < block.length; i++) block[i] = Math.min(1, Math.max(-1, block[i]!));
      yield block;
    }
    carry = bytes.slice(whole);
  }
}

/** Opens `path` with ffprobe + ffmpeg. `format` names it in errors ("MP3 audio"). */
export async function openWithFfmpeg(run: RunProcess, path: string, format: string): Promise<DecodedStream> {
  const probeArgs = ['-v', 'error', '-select_streams', 'a:0', '-show_entries', 'stream=sample_rate:format=duration'];
  let probe;
  try {
    probe = await collect(run('ffprobe', [...probeArgs, '-of', 'json', path]));
  } catch (error) {
    throw noDecoderError(path, format, error);
  }
  if (probe.exitCode !== 0)
    throw new SpeechFaceError('UNSUPPORTED_INPUT', `${path}: ffmpeg cannot read ${format}: ${lastLine(probe.stderr)}`);
  const info = JSON.parse(probe.text) as { streams?: { sample_rate?: string }[]; format?: { duration?: string } };
  const sampleRateHz = Number(info.streams?.[0]?.sample_rate);
  if (!Number.isFinite(sampleRateHz) || sampleRateHz <= 0)
    throw new SpeechFaceError('UNSUPPORTED_INPUT', `${path} (${format}) has no audio stream`);
  const duration = Number(info.format?.duration);
  const decoder = run('ffmpeg', [
    ...['-v', 'error', '-nostdin', '-i', path, '-map', '0:a:0', '-vn', '-ac', '1'],
    ...['-c:a', 'pcm_f32le', '-f', 'f32le', 'pipe:1'],
  ]);
  const exited = decoder.exited.catch((error: unknown) => {
    throw noDecoderError(path, format, error);
  });
  async function* blocks(): AsyncGenerator<Float32Array> {
    yield* floatBlocks(decoder.stdout);
    const { exitCode, stderr } = await exited;
    if (exitCode !== 0)
      throw new SpeechFaceError('UNSUPPORTED_INPUT', `${path}: ffmpeg failed to decode ${format}: ${lastLine(stderr)}`);
  }
  return {
    sampleRateHz,
    seconds: Number.isFinite(duration) && duration > 0 ? duration : undefined,
    blocks: blocks(),
    close: async () => {
      decoder.kill();
      await exited.catch(() => undefined);
    },
  };
}
