// Model frames → CSV or JSON text for the CLI.
import type { ModelFrame } from '../inference/fapStream.ts';

/** Seconds and FAP values rounded for text: 1 µs and 1e-4 FAP units, far below what a face can show. */
const round = (value: number, digits: number): number => Number(value.toFixed(digits)) + 0; // + 0: no "-0"

export function framesToCsv(frames: readonly ModelFrame[], faps: readonly number[]): string {
  const lines = [['time', ...faps.map((fap) => `fap${fap}`)].join(',')];
  for (const frame of frames)
    lines.push([round(frame.time, 6), ...faps.map((fap) => round(frame.values[fap]!, 4))].join(','));
  return `${lines.join('\n')}\n`;
}

export function framesToJson(
  frames: readonly ModelFrame[],
  faps: readonly number[],
  meta: { model: string; frameRateHz: number; inputSampleRateHz: number; inputSeconds: number },
): string {
  return `${JSON.stringify({
    model: meta.model,
    inputSampleRateHz: meta.inputSampleRateHz,
    inputSeconds: round(meta.inputSeconds, 6),
    frameRateHz: meta.frameRateHz,
    units: 'FAP',
    faps,
    frames: frames.map((frame) => ({
      time: round(frame.time, 6),
      values: faps.map((fap) => round(frame.values[fap]!, 4)),
    })),
  })}\n`;
}
