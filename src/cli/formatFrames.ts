// Model frames → CSV or JSON text for the CLI, written piece by piece (head, rows as frames come, tail), so an
// hour of frames never has to be held as objects.
import type { ModelFrame } from '../inference/fapStream.ts';

/** Seconds and FAP values rounded for text: 1 µs and 1e-4 FAP units, far below what a face can show. */
export const round = (value: number, digits: number): number => Number(value.toFixed(digits)) + 0; // + 0: no "-0"

/**
 * `String(round(value, digits))` without the number in between (the CSV's hot path): `toFixed`'s text with its
 * trailing zeros (and point) dropped, "-0" as "0". The same text wherever it has at most 15 significant digits
 * (|value| < 10^(15 − digits)): a double prints as the shortest decimal that reads back as it, and no two such
 * decimals read back as the same double. Elsewhere (and NaN, ±∞) it is `String(round(value, digits))` itself.
 */
export function roundedText(value: number, digits: number): string {
  if (!(Math.abs(value) < 10 ** (15 - digits))) return String(round(value, digits));
  const fixed = value.toFixed(digits);
  let end = fixed.length;
  if (digits > 0) {
    while (fixed.charCodeAt(end - 1) === 48) end -= 1; // '0'
    if (fixed.charCodeAt(end - 1) === 46) end -= 1; // '.'
  }
  const text = end === fixed.length ? fixed : fixed.slice(0, end);
  return text === '-0' ? '0' : text;
}

export interface FramesMeta {
  model: string;
  frameRateHz: number;
  inputSampleRateHz: number;
  /** Length of the input in seconds; the CLI sets it once the input is read (compressed inputs tell it late). */
  inputSeconds: number;
  /** The input's path as given (Rhubarb's `soundFile`). */
  soundFile: string;
}

/**
 * A text format written in order: `head`, then `rows(frames)` for each batch of frames, then `tail`. The CLI reads
 * `head` and `tail` after the last rows, so they may use the input's length.
 */
export interface FrameText {
  readonly head: string;
  rows(frames: readonly ModelFrame[]): string;
  readonly tail: string;
}

/** Joins JSON array items written batch by batch: a comma before every item but the first. */
export function jsonItems(): (items: readonly string[]) => string {
  let first = true;
  return (items) => {
    if (items.length === 0) return '';
    const text = `${first ? '' : ','}${items.join(',')}`;
    first = false;
    return text;
  };
}

/** `{ model, inputSampleRateHz, inputSeconds, frameRateHz, ...fields, "frames":[` : a frames JSON up to its items. */
export function jsonFramesHead(meta: FramesMeta, fields: Record<string, unknown>): string {
  const header = JSON.stringify({
    model: meta.model,
    inputSampleRateHz: meta.inputSampleRateHz,
    inputSeconds: round(meta.inputSeconds, 6),
    frameRateHz: meta.frameRateHz,
    ...fields,
  });
  return `${header.slice(0, -1)},"frames":[`;
}

export function csvText(faps: readonly number[]): FrameText {
  return {
    head: `${['time', ...faps.map((fap) => `fap${fap}`)].join(',')}\n`,
    rows: (frames) =>
      frames
        .map(
          (frame) =>
            `${[roundedText(frame.time, 6), ...faps.map((fap) => roundedText(frame.values[fap]!, 4))].join(',')}\n`,
        )
        .join(''),
    tail: '',
  };
}

export function jsonText(faps: readonly number[], meta: FramesMeta): FrameText {
  const items = jsonItems();
  return {
    get head() {
      return jsonFramesHead(meta, { units: 'FAP', faps });
    },
    rows: (frames) =>
      items(
        frames.map((frame) =>
          JSON.stringify({ time: round(frame.time, 6), values: faps.map((fap) => round(frame.values[fap]!, 4)) }),
        ),
      ),
    tail: ']}\n',
  };
}

export function framesToCsv(frames: readonly ModelFrame[], faps: readonly number[]): string {
  const text = csvText(faps);
  return text.head + text.rows(frames) + text.tail;
}

export function framesToJson(frames: readonly ModelFrame[], faps: readonly number[], meta: FramesMeta): string {
  const text = jsonText(faps, meta);
  const rows = text.rows(frames);
  return text.head + rows + text.tail;
}
