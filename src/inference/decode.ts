// Model outputs → FAP values (docs/contract.md "ONNX model"): `direct` outputs are FAP values; `binary_pattern`
// outputs are sigmoid bits, most significant first, coding an index into the pattern book.
import { createFapValues, type FapValues } from '../fap/fapFrame.ts';
import type { DecodeConfig, PatternBook } from './sidecar.ts';

/** The pattern index coded by `bits` outputs, bit ≥ 0.5 is 1, clamped to the last pattern. */
export function decodePatternIndex(outputs: Float32Array, bits: number, patternCount: number): number {
  let code = 0;
  for (let b = 0; b < bits; b += 1) code = code * 2 + ((outputs[b] ?? 0) >= 0.5 ? 1 : 0);
  return Math.min(code, patternCount - 1);
}

export interface Decoder {
  /** Output values per model frame. */
  readonly outputDimension: number;
  /** Writes one frame's FAP values (length 69, indexed by FAP number) from one output row `[outputDimension]`. */
  decode(outputs: Float32Array, target: FapValues): void;
}

export function createDecoder(decode: DecodeConfig, faps: readonly number[], patterns?: PatternBook): Decoder {
  if (decode.kind === 'direct') {
    return {
      outputDimension: faps.length,
      decode(outputs, target) {
        for (let i = 0; i < faps.length; i += 1) target[faps[i]!] = outputs[i]!;
      },
    };
  }
  if (!patterns) throw new RangeError('binary_pattern decoding needs a pattern book');
  const { bits } = decode;
  return {
    outputDimension: bits,
    decode(outputs, target) {
      const centroid = patterns.centroids[decodePatternIndex(outputs, bits, patterns.centroids.length)]!;
      for (let i = 0; i < patterns.faps.length; i += 1) target[patterns.faps[i]!] = centroid[i]!;
    },
  };
}

/** Decodes `[frames, outputDimension]` row-major outputs into one FapValues per frame. */
export function decodeFrames(decoder: Decoder, outputs: Float32Array, frames: number): FapValues[] {
  const result: FapValues[] = [];
  for (let n = 0; n < frames; n += 1) {
    const values = createFapValues();
    decoder.decode(outputs.subarray(n * decoder.outputDimension, (n + 1) * decoder.outputDimension), values);
    result.push(values);
  }
  return result;
}
