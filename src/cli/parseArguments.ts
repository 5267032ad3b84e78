// `speechface analyze IN [--model M] [--format F] [--out FILE|DIR]`: argument parsing and help texts, no side effects.
// `speechface bake` is parsed by bakeArguments.ts.
import { parseBakeArguments, type BakeArguments } from './bakeArguments.ts';

/** What `--format` writes; `OUTPUT_EXTENSIONS` names the file each gets when a folder is analysed. */
export const OUTPUT_FORMATS = ['csv', 'json', 'arkit-csv', 'visemes', 'rhubarb', 'rhubarb-tsv'] as const;
export type OutputFormat = (typeof OUTPUT_FORMATS)[number];

export const OUTPUT_EXTENSIONS: Readonly<Record<OutputFormat, string>> = {
  csv: '.csv',
  json: '.json',
  'arkit-csv': '.csv',
  visemes: '.json',
  rhubarb: '.json',
  'rhubarb-tsv': '.tsv',
};

export interface AnalyzeArguments {
  command: 'analyze';
  /** An audio or video file, or a folder of them (then `out` is the output folder). */
  input: string;
  /** Path of the sidecar NAME.json (or NAME.onnx, whose sidecar is next to it); undefined: the shipped default. */
  model: string | undefined;
  format: OutputFormat;
  /** Output file (a folder when `input` is one); undefined: standard output. */
  out: string | undefined;
}

export type CliArguments =
  | AnalyzeArguments
  | BakeArguments
  | { command: 'help'; topic: 'general' | 'analyze' | 'bake' }
  | { command: 'version' };

export const USAGE = `Usage: speechface analyze IN [--model MODEL.json] [--format FORMAT] [--out FILE|DIR]
       speechface bake IN [--avatar FACE.glb] --out TALKING.glb [--model MODEL.json] [--idle]
       speechface analyze --help     (the formats and an example)
       speechface bake --help        (the baked glTF and an example)
       speechface --version

  Speech in, MPEG-4 FAP frames, ARKit weights, visemes or Rhubarb mouth cues out, with the browser library's runtime;
  or a glTF binary of the face (the default head or your avatar) animated by the speech, its audio beside it.`;

export const ANALYZE_USAGE = `Usage: speechface analyze IN [--model MODEL.json] [--format FORMAT] [--out FILE|DIR]

  IN        WAV (8/16/24/32-bit PCM or 32/64-bit float, 8 to 96 kHz, channels averaged), read by speechface itself;
            mp3, ogg/opus, flac, m4a/aac and the audio of video files (mp4, mkv, webm, mov, ...) through ffmpeg,
            which must be on PATH (Debian/Ubuntu: apt install ffmpeg; macOS: brew install ffmpeg).
            A folder: every audio/video file in it, one output per file (name.ext -> DIR/name<format ext>).
  --model   a model sidecar (NAME.json next to NAME.onnx); default: the shipped default model
  --format  csv (default)  "time,fap3,fap4,...": one row per model frame, time in s, values in FAP units
            json           { model, frameRateHz, faps, frames: [{ time, values }] }
            arkit-csv      ARKit-52 weights 0..1 per frame in Live Link Face's CSV columns
                           (Timecode,BlendShapeCount,EyeBlinkLeft,...,RightEyeRoll)
            visemes        { visemes: [15 Oculus names], frames: [{ time, weights: [15] }] }, weights 0..1
            rhubarb        Rhubarb Lip Sync JSON: { metadata: { soundFile, duration }, mouthCues: [{ start, end,
                           value }] }, values A-H and X
            rhubarb-tsv    Rhubarb Lip Sync TSV: "start<TAB>value" lines, the last one the end with X
  --out     write to FILE (to folder DIR for a folder IN) instead of standard output

  A progress bar is drawn on standard error for inputs over 10 s when it is a terminal.

Example:
  npx speechface analyze interview.mp3 --format rhubarb --out interview.json
  npx speechface analyze takes/ --format arkit-csv --out takes-arkit/`;

export class UsageError extends Error {
  override readonly name = 'UsageError';
}

export function parseArguments(argv: readonly string[]): CliArguments {
  const [command, ...rest] = argv;
  if (command === undefined || command === 'help' || command === '--help' || command === '-h')
    return { command: 'help', topic: rest[0] === 'analyze' || rest[0] === 'bake' ? rest[0] : 'general' };
  if (command === '--version' || command === 'version') return { command: 'version' };
  if (command === 'bake') return parseBakeArguments(rest);
  if (command !== 'analyze')
    throw new UsageError(`unknown command "${command}": the commands are "analyze" and "bake"`);
  let input: string | undefined;
  let model: string | undefined;
  let format: OutputFormat = 'csv';
  let out: string | undefined;
  const help = walkArguments(rest, (flag, value, argument) => {
    if (flag === '--help' || flag === '-h') return true;
    else if (flag === '--model') model = value();
    else if (flag === '--out') out = value();
    else if (flag === '--format') {
      const chosen = value();
      if (!(OUTPUT_FORMATS as readonly string[]).includes(chosen))
        throw new UsageError(
          `--format is "${chosen}"; choose csv or json (FAP frames), arkit-csv, visemes, rhubarb or rhubarb-tsv`,
        );
      format = chosen as OutputFormat;
    } else if (argument.startsWith('-')) throw new UsageError(`unknown option ${flag}`);
    else if (input === undefined) input = argument;
    else throw new UsageError(`one input file only, or one folder (got "${input}" and "${argument}")`);
    return false;
  });
  if (help) return { command: 'help', topic: 'analyze' };
  if (input === undefined) throw new UsageError('analyze needs an input audio file or folder');
  return { command: 'analyze', input, model, format, out };
}

/**
 * Walks a command's arguments in order: `visit(flag, value, argument)` for each, where `flag` is the argument up to
 * an `=` and `value()` takes the flag's value (after the `=`, else the next argument; UsageError when there is
 * none). Stops when `visit` returns true (`--help`) and says whether it did.
 */
export function walkArguments(
  rest: readonly string[],
  visit: (flag: string, value: () => string, argument: string) => boolean,
): boolean {
  for (let i = 0; i < rest.length; i += 1) {
    const argument = rest[i]!;
    const [flag = argument, inline] = argument.startsWith('--') ? argument.split(/=(.*)/s, 2) : [argument];
    const value = (): string => {
      const next = inline ?? rest[++i];
      if (next === undefined || next === '') throw new UsageError(`${flag} needs a value`);
      return next;
    };
    if (visit(flag, value, argument)) return true;
  }
  return false;
}
