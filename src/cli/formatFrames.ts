// Model frames → CSV or JSON text for the CLI, written piece by piece (head, rows as frames come, tail), so an
// hour of frames never has to be held as objects.
import type { ModelFrame } from '../inference/fapStream.ts';

/** Seconds and FAP values rounded for text: 1 µs and 1e-4 FAP units, far below what a face can show. */
const round = (value: number, digits: number): number => Number(value.toFixed(digits)) + 0; // + 0: no "-0"

export interface FramesMeta {
  model: string;
  frameRateHz: number;
  inputSampleRateHz: number;
  inputSeconds: number;
}

/** A text format written in order: `head`, then `rows(frames)` for each batch of frames, then `tail`. */
export interface FrameText {
  readonly head: string;
  rows(frames: readonly ModelFrame[]): string;
  readonly tail: string;
}

export function csvText(faps: readonly number[]): FrameText {
  return {
    head: `${['time', ...faps.map((fap) => `fap${fap}`)].join(',')}\n`,
    rows: (frames) =>
      frames
        .map((frame) => `${[round(frame.time, 6), ...faps.map((fap) => round(frame.values[fap]!, 4))].join(',')}\n`)
        .join(''),
    tail: '',
  };
}

export function jsonText(faps: readonly number[], meta: FramesMeta): FrameText {
  const header = JSON.stringify({
    model: meta.model,
    inputSampleRateHz: meta.inputSampleRateHz,
    inputSeconds: round(meta.inputSeconds, 6),
    frameRateHz: meta.frameRateHz,
    units: 'FAP',
    faps,
  });
  let first = true;
  return {
    head: `${header.slice(0, -1)},"frames":[`,
    rows: (frames) =>
      frames
        .map((frame) => {
          const text = JSON.stringify({
            time: round(frame.time, 6),
            values: faps.map((fap) => round(frame.values[fap]!, 4)),
          });
          const separated = first ? text : `,${text}`;
          first = false;
          return separated;
        })
        .join(''),
    tail: ']}\n',
  };
}

export function framesToCsv(frames: readonly ModelFrame[], faps: readonly number[]): string {
  const text = csvText(faps);
  return text.head + text.rows(frames) + text.tail;
}

export function framesToJson(frames: readonly ModelFrame[], faps: readonly number[], meta: FramesMeta): string {
  const text = jsonText(faps, meta);
  return text.head + text.rows(frames) + text.tail;
}
