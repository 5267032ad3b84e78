// The `speechface` command: `analyze` an audio/video file or a folder of them with the shipped runtime (the same
// code the browser runs). File and process access come in through `CliIo` (bin/nodeIo.mjs gives node's), so this
// stays platform-free. The input is read in blocks and analysed as it is read: an hour-long file takes bounded
// memory besides the output text.
import { memoryByteReader, readWavBlocks, readWavLayout, type ByteReader } from '../audio/wavFile.ts';
import { SpeechFaceError } from '../errors.ts';
import { analyzeBlocks, type AnalyzeOptions } from '../inference/analyzeAudio.ts';
import { loadModel, type LoadedModel } from '../inference/loadModel.ts';
import { DEFAULT_MODEL_NAMES } from '../inference/modelChoice.ts';
import { checkSidecarSize } from '../inference/sidecar.ts';
import { VERSION } from '../version.ts';
import { AUDIO_FILE_EXTENSIONS, describeFormat, extensionOf, isWav } from './audioFormat.ts';
import { noDecoderError, openWithFfmpeg, type RunProcess } from './ffmpegAudio.ts';
import type { FramesMeta } from './formatFrames.ts';
import { frameTextFor } from './outputFormats.ts';
import { BAKE_USAGE } from './bakeArguments.ts';
import {
  ANALYZE_USAGE,
  OUTPUT_EXTENSIONS,
  parseArguments,
  USAGE,
  UsageError,
  type AnalyzeArguments,
} from './parseArguments.ts';
import { ProgressBar } from './progressBar.ts';

export interface CliIo {
  stdout(text: string): void;
  stderr(text: string): void;
  /** Sidecar used when --model is not given; absent: the playback kind's shipped model in `modelsFolder`. */
  defaultModel?: string;
  /**
   * The shipped models' folder (bin/nodeIo.mjs: public/models in a checkout, dist/models in the package): without
   * --model and `defaultModel` the CLI loads `DEFAULT_MODEL_NAMES.playback` from it, the model the runtime gives a
   * sound it has whole (docs/api-runtime.md, "Which model a source gets").
   */
  modelsFolder?: string;
  readFile(path: string): Promise<Uint8Array>;
  /** Opens the input for reading in blocks; without it the input is read whole with `readFile`. */
  openFile?(path: string): Promise<ByteReader & { close(): Promise<void> }>;
  /** Writes a file (text, or bytes: `bake`'s .glb and .wav), making its folder when missing. */
  writeFile(path: string, content: string | Uint8Array): Promise<void>;
  /** The names in a folder; undefined when `path` is not a folder. Without it a folder input is refused. */
  listDirectory?(path: string): Promise<string[] | undefined>;
  /** Starts a process (ffmpeg, ffprobe); without it only WAV is read. */
  runProcess?: RunProcess;
  /** Whether standard error is a terminal (`process.stderr.isTTY`): only then is a progress bar drawn. */
  stderrIsTerminal?: boolean;
  /** Feature code override (tests only). */
  analyzeOptions?: AnalyzeOptions;
}

/** Runs the CLI; resolves with the exit code: 0 done, 1 failed, 2 bad usage. */
export async function runCli(argv: readonly string[], io: CliIo): Promise<number> {
  let parsed;
  try {
    parsed = parseArguments(argv);
  } catch (error) {
    if (!(error instanceof UsageError)) throw error;
    io.stderr(`speechface: ${error.message}\n\n${USAGE}\n`);
    return 2;
  }
  if (parsed.command === 'help') {
    io.stdout(`${parsed.topic === 'analyze' ? ANALYZE_USAGE : parsed.topic === 'bake' ? BAKE_USAGE : USAGE}\n`);
    return 0;
  }
  if (parsed.command === 'version') {
    io.stdout(`${VERSION}\n`);
    return 0;
  }
  // Loaded only for bake: `analyze` never loads three.js, the faces or the exporter.
  if (parsed.command === 'bake') return (await import('./runBake.ts')).runBake(parsed, io);
  const folderNames = await io.listDirectory?.(parsed.input);
  if (folderNames !== undefined && parsed.out === undefined) {
    io.stderr(`speechface: ${parsed.input} is a folder: give --out DIR for its outputs\n\n${ANALYZE_USAGE}\n`);
    return 2;
  }
  let model: LoadedModel;
  try {
    model = await loadCliModel(io, cliModelPath(io, parsed.model));
  } catch (error) {
    return fail(io, error);
  }
  try {
    if (folderNames === undefined) {
      const text = await analyzeFile(io, model, parsed, parsed.input);
      if (parsed.out) await io.writeFile(parsed.out, text);
      else io.stdout(text);
      return 0;
    }
    const inputs = folderNames
      .filter(
        (name) => !name.startsWith('.') && (AUDIO_FILE_EXTENSIONS as readonly string[]).includes(extensionOf(name)),
      )
      .sort();
    if (inputs.length === 0)
      throw new SpeechFaceError(
        'UNSUPPORTED_INPUT',
        `the folder ${parsed.input} holds no audio or video file (${AUDIO_FILE_EXTENSIONS.join(' ')})`,
      );
    let failed = 0;
    // name.ext → name.<format ext>; two inputs of one name (take.wav, take.mp3) keep theirs: take.wav.csv, take.mp3.csv.
    const stemOf = (name: string) => name.slice(0, name.length - extensionOf(name).length);
    const stemCounts = new Map<string, number>();
    for (const name of inputs) stemCounts.set(stemOf(name), (stemCounts.get(stemOf(name)) ?? 0) + 1);
    for (const name of inputs) {
      const path = joinPath(parsed.input, name);
      const stem = stemCounts.get(stemOf(name))! > 1 ? name : stemOf(name);
      const out = joinPath(parsed.out!, `${stem}${OUTPUT_EXTENSIONS[parsed.format]}`);
      try {
        await io.writeFile(out, await analyzeFile(io, model, parsed, path));
      } catch (error) {
        fail(io, error);
        failed += 1;
      }
    }
    return failed === 0 ? 0 : 1;
  } catch (error) {
    return fail(io, error);
  } finally {
    await model.dispose();
  }
}

export function fail(io: CliIo, error: unknown): 1 {
  io.stderr(`speechface: ${error instanceof Error ? error.message : String(error)}\n`);
  return 1;
}

/** The sidecar the CLI loads: `--model`, else `io.defaultModel`, else the playback default in `io.modelsFolder`. */
export function cliModelPath(io: CliIo, given: string | undefined): string {
  if (given !== undefined) return given;
  if (io.defaultModel !== undefined) return io.defaultModel;
  if (io.modelsFolder === undefined)
    throw new SpeechFaceError('MODEL_LOAD_FAILED', 'no model to load: no --model, and no shipped models folder');
  return `${io.modelsFolder.replace(/\/$/, '')}/${DEFAULT_MODEL_NAMES.playback}.json`;
}

export async function loadCliModel(io: CliIo, modelPath: string): Promise<LoadedModel> {
  const sidecarPath = sidecarFor(modelPath);
  const sidecarText = await readInput(io, sidecarPath, 'MODEL_LOAD_FAILED', 'the model sidecar');
  checkSidecarSize(sidecarText.byteLength, `the sidecar ${sidecarPath}`);
  let sidecar: unknown;
  try {
    sidecar = JSON.parse(new TextDecoder().decode(sidecarText));
  } catch (error) {
    throw new SpeechFaceError('MODEL_LOAD_FAILED', `${sidecarPath} is not valid JSON: ${String(error)}`);
  }
  const modelFile = (sidecar as { modelFile?: unknown } | null)?.modelFile;
  if (typeof modelFile !== 'string')
    throw new SpeechFaceError('MODEL_INCOMPATIBLE', `${sidecarPath}: "modelFile" must name the ONNX file next to it`);
  const onnx = await readInput(io, nextTo(sidecarPath, modelFile), 'MODEL_LOAD_FAILED', 'the ONNX model');
  // The streaming model, else the sequence model, when the sidecar names one: each layer once per frame, not once per
  // window (many times faster). The package ships only the streaming model of each shipped model.
  const networks = sidecar as Partial<Record<'sequence' | 'streaming', { modelFile?: unknown }>>;
  for (const kind of ['streaming', 'sequence'] as const) {
    const file = networks[kind]?.modelFile;
    if (typeof file !== 'string') continue;
    const bytes = await readInput(io, nextTo(sidecarPath, file), 'MODEL_LOAD_FAILED', `the ${kind} model`);
    const network = kind === 'streaming' ? { streamingOnnx: bytes } : { sequenceOnnx: bytes };
    return loadModel({ sidecar, onnx, ...network, label: sidecarPath });
  }
  return loadModel({ sidecar, onnx, label: sidecarPath });
}

/** One input → the whole output text of `args.format`. */
async function analyzeFile(io: CliIo, model: LoadedModel, args: AnalyzeArguments, path: string): Promise<string> {
  const audio = await openAudio(io, path);
  try {
    const meta: FramesMeta = {
      model: model.sidecar.name,
      frameRateHz: model.sidecar.output.frameRateHz,
      inputSampleRateHz: audio.sampleRateHz,
      inputSeconds: audio.seconds ?? 0,
      soundFile: path,
    };
    const format = frameTextFor(args.format, model.sidecar.output.faps, meta);
    const progress = new ProgressBar(io.stderr, io.stderrIsTerminal === true, audio.seconds, path);
    let samples = 0;
    async function* counted(): AsyncGenerator<Float32Array> {
      for await (const block of audio.blocks) {
        samples += block.length;
        yield block;
      }
    }
    const rows: string[] = [];
    try {
      const options = { ...io.analyzeOptions, label: path };
      for await (const frames of analyzeBlocks(model, counted(), audio.sampleRateHz, options)) {
        rows.push(format.rows(frames));
        progress.update(samples / audio.sampleRateHz);
      }
    } finally {
      progress.finish();
    }
    meta.inputSeconds = samples / audio.sampleRateHz; // what was decoded, not what the container claimed
    return format.head + rows.join('') + format.tail;
  } finally {
    await audio.close();
  }
}

export interface AudioInput {
  sampleRateHz: number;
  /** Length in seconds before reading it; undefined when unknown. */
  seconds: number | undefined;
  blocks: Iterable<Float32Array> | AsyncIterable<Float32Array>;
  close(): Promise<void>;
}

/** WAV through speechface's own reader; anything else through ffmpeg when the CLI can run it. */
export async function openAudio(io: CliIo, path: string): Promise<AudioInput> {
  const input = await openInput(io, path);
  try {
    const firstBytes = await input.read(0, 12);
    if (!isWav(firstBytes, path)) {
      await input.close();
      const format = describeFormat(firstBytes, path);
      if (!io.runProcess) throw noDecoderError(path, format);
      return await openWithFfmpeg(io.runProcess, path, format);
    }
    const layout = await readWavLayout(input, path);
    return {
      sampleRateHz: layout.sampleRateHz,
      seconds: layout.frames / layout.sampleRateHz,
      blocks: readWavBlocks(input, layout),
      close: () => input.close(),
    };
  } catch (error) {
    await input.close().catch(() => undefined);
    throw error;
  }
}

/** `NAME.onnx` → `NAME.json`; anything else is taken as the sidecar. */
function sidecarFor(model: string): string {
  return model.endsWith('.onnx') ? `${model.slice(0, -'.onnx'.length)}.json` : model;
}

/** `name` in the folder of `file` (a relative `name`), or `name` itself when absolute. */
function nextTo(file: string, name: string): string {
  if (/^([\\/]|[A-Za-z]:[\\/])/.test(name)) return name;
  const slash = Math.max(file.lastIndexOf('/'), file.lastIndexOf('\\'));
  return slash < 0 ? name : `${file.slice(0, slash + 1)}${name}`;
}

function joinPath(folder: string, name: string): string {
  return /[\\/]$/.test(folder) ? `${folder}${name}` : `${folder}/${name}`;
}

async function openInput(io: CliIo, path: string): Promise<ByteReader & { close(): Promise<void> }> {
  if (!io.openFile)
    return { ...memoryByteReader(await readInput(io, path, 'UNSUPPORTED_INPUT', 'the input')), close: async () => {} };
  try {
    return await io.openFile(path);
  } catch (error) {
    throw inputError('UNSUPPORTED_INPUT', 'the input', path, error);
  }
}

async function readInput(
  io: CliIo,
  path: string,
  code: 'MODEL_LOAD_FAILED' | 'UNSUPPORTED_INPUT',
  what: string,
): Promise<Uint8Array> {
  try {
    return await io.readFile(path);
  } catch (error) {
    throw inputError(code, what, path, error);
  }
}

function inputError(code: 'MODEL_LOAD_FAILED' | 'UNSUPPORTED_INPUT', what: string, path: string, error: unknown) {
  const reason = (error as { code?: string }).code === 'ENOENT' ? 'does not exist' : String(error);
  return new SpeechFaceError(code, `${what} ${path} ${reason}`);
}
