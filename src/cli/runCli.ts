// The `speechface` command: `analyze` a WAV with the shipped runtime (the same code the browser runs).
// File access comes in through `CliIo` (bin/speechface.mjs passes node:fs), so this stays platform-free. The input
// is read in blocks and analysed as it is read: an hour-long file takes bounded memory besides the output text.
import { memoryByteReader, readWavBlocks, readWavLayout, type ByteReader } from '../audio/wavFile.ts';
import { SpeechFaceError } from '../errors.ts';
import { analyzeBlocks, type AnalyzeOptions } from '../inference/analyzeAudio.ts';
import { loadModel } from '../inference/loadModel.ts';
import { VERSION } from '../version.ts';
import { csvText, jsonText } from './formatFrames.ts';
import { parseArguments, USAGE, UsageError } from './parseArguments.ts';

export interface CliIo {
  stdout(text: string): void;
  stderr(text: string): void;
  /** Sidecar used when --model is not given. */
  defaultModel: string;
  readFile(path: string): Promise<Uint8Array>;
  /** Opens the input for reading in blocks; without it the input is read whole with `readFile`. */
  openFile?(path: string): Promise<ByteReader & { close(): Promise<void> }>;
  writeFile(path: string, text: string): Promise<void>;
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
    io.stdout(`${USAGE}\n`);
    return 0;
  }
  if (parsed.command === 'version') {
    io.stdout(`${VERSION}\n`);
    return 0;
  }
  try {
    const sidecarPath = sidecarFor(parsed.model ?? io.defaultModel);
    const sidecarText = await readInput(io, sidecarPath, 'MODEL_LOAD_FAILED', 'the model sidecar');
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
    const model = await loadModel({ sidecar, onnx: new Uint8Array(onnx), label: sidecarPath });
    try {
      const input = await openInput(io, parsed.input);
      try {
        const layout = await readWavLayout(input, parsed.input);
        const faps = model.sidecar.output.faps;
        const format =
          parsed.format === 'csv'
            ? csvText(faps)
            : jsonText(faps, {
                model: model.sidecar.name,
                frameRateHz: model.sidecar.output.frameRateHz,
                inputSampleRateHz: layout.sampleRateHz,
                inputSeconds: layout.frames / layout.sampleRateHz,
              });
        const parts = [format.head];
        const blocks = readWavBlocks(input, layout);
        const options = { ...io.analyzeOptions, label: parsed.input };
        for await (const frames of analyzeBlocks(model, blocks, layout.sampleRateHz, options))
          parts.push(format.rows(frames));
        parts.push(format.tail);
        const text = parts.join('');
        if (parsed.out) await io.writeFile(parsed.out, text);
        else io.stdout(text);
      } finally {
        await input.close();
      }
    } finally {
      await model.dispose();
    }
    return 0;
  } catch (error) {
    io.stderr(`speechface: ${error instanceof Error ? error.message : String(error)}\n`);
    return 1;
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
