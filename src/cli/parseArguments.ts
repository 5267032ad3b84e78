// `speechface analyze IN.wav [--model M] [--format csv|json] [--out FILE]`: argument parsing, no side effects.

export const OUTPUT_FORMATS = ['csv', 'json'] as const;
export type OutputFormat = (typeof OUTPUT_FORMATS)[number];

export interface AnalyzeArguments {
  command: 'analyze';
  input: string;
  /** Path of the sidecar NAME.json (or NAME.onnx, whose sidecar is next to it); undefined: the shipped default. */
  model: string | undefined;
  format: OutputFormat;
  /** Output file; undefined: standard output. */
  out: string | undefined;
}

export type CliArguments = AnalyzeArguments | { command: 'help' } | { command: 'version' };

export const USAGE = `Usage: speechface analyze IN.wav [--model MODEL.json] [--format csv|json] [--out FILE]

  Speech in, MPEG-4 FAP frames out, with the same runtime as the browser library.
  IN.wav    WAV: 8/16/24/32-bit PCM or 32/64-bit float, 8 to 96 kHz, any channel count (averaged)
  --model   a model sidecar (NAME.json next to NAME.onnx); default: the shipped default model
  --format  csv (default): header "time,fap3,fap4,...", one row per model frame, time in seconds, FAP units;
            json: { model, frameRateHz, faps, frames: [{ time, values }] }
  --out     write to FILE instead of standard output`;

export class UsageError extends Error {
  override readonly name = 'UsageError';
}

export function parseArguments(argv: readonly string[]): CliArguments {
  const [command, ...rest] = argv;
  if (command === undefined || command === 'help' || command === '--help' || command === '-h')
    return { command: 'help' };
  if (command === '--version' || command === 'version') return { command: 'version' };
  if (command !== 'analyze') throw new UsageError(`unknown command "${command}": the only command is "analyze"`);
  let input: string | undefined;
  let model: string | undefined;
  let format: OutputFormat = 'csv';
  let out: string | undefined;
  for (let i = 0; i < rest.length; i += 1) {
    const argument = rest[i]!;
    const [flag, inline] = argument.startsWith('--') ? argument.split(/=(.*)/s, 2) : [argument, undefined];
    const value = (): string => {
      const next = inline ?? rest[++i];
      if (next === undefined || next === '') throw new UsageError(`${flag} needs a value`);
      return next;
    };
    if (flag === '--help' || flag === '-h') return { command: 'help' };
    else if (flag === '--model') model = value();
    else if (flag === '--out') out = value();
    else if (flag === '--format') {
      const chosen = value();
      if (!(OUTPUT_FORMATS as readonly string[]).includes(chosen))
        throw new UsageError(`--format is "${chosen}"; choose csv or json`);
      format = chosen as OutputFormat;
    } else if (argument.startsWith('-')) throw new UsageError(`unknown option ${flag}`);
    else if (input === undefined) input = argument;
    else throw new UsageError(`one input file only (got "${input}" and "${argument}")`);
  }
  if (input === undefined) throw new UsageError('analyze needs an input WAV file');
  return { command: 'analyze', input, model, format, out };
}
