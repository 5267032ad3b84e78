// What the sequence- and streaming-model tests share: a run of frames from consecutive windows, a stream fed in
// chunks, FAP frames as a matrix, and the contract's scaled difference between two networks' outputs.
import type { FapStream, ModelFrame } from '../../../../src/inference/fapStream.ts';
import { decodeArray, type StoredArray } from './goldenArrays.ts';

/** Window geometry of a model: T frames per window, D features per frame, `step` frames between windows. */
export interface WindowShape {
  windowFrames: number;
  dimension: number;
  step: number;
}

/** Consecutive windows `[N, T, D]`, `step` frames apart → the run of frames they cover, `[T + step·(N − 1), D]`. */
export function runOfFrames(windows: Float32Array, count: number, shape: WindowShape): Float32Array {
  const { windowFrames, dimension, step } = shape;
  const size = windowFrames * dimension;
  const frames = new Float32Array((windowFrames + step * (count - 1)) * dimension);
  frames.set(windows.subarray(0, size));
  for (let n = 1; n < count; n += 1)
    frames.set(
      windows.subarray(n * size + (windowFrames - step) * dimension, (n + 1) * size),
      (windowFrames + step * (n - 1)) * dimension,
    );
  return frames;
}

/** Largest |actual − expected| / (1 + rms_k) over `[N, K]` outputs (rms_k: output k's RMS in `expected`). */
export function worstScaledDifference(actual: Float32Array, expected: Float32Array, outputs: number): number {
  const frames = expected.length / outputs;
  let worst = 0;
  for (let k = 0; k < outputs; k += 1) {
    let squares = 0;
    for (let n = 0; n < frames; n += 1) squares += expected[n * outputs + k]! ** 2;
    const scale = 1 + Math.sqrt(squares / frames);
    for (let n = 0; n < frames; n += 1)
      worst = Math.max(worst, Math.abs(actual[n * outputs + k]! - expected[n * outputs + k]!) / scale);
  }
  return worst;
}

/** `[frames, fapIds.length]` values of `fapIds` in each frame. */
export function fapMatrix(frames: ModelFrame[], fapIds: readonly number[]): Float32Array {
  const values = new Float32Array(frames.length * fapIds.length);
  frames.forEach((frame, n) => fapIds.forEach((fap, k) => (values[n * fapIds.length + k] = frame.values[fap]!)));
  return values;
}

/** Every frame of `samples` pushed `chunkSamples` at a time, then flushed, as a live source feeds a stream. */
export async function streamInChunks(
  stream: FapStream,
  samples: Float32Array,
  chunkSamples: number,
): Promise<ModelFrame[]> {
  const frames: ModelFrame[] = [];
  for (let start = 0; start < samples.length; start += chunkSamples)
    frames.push(...(await stream.push(samples.subarray(start, start + chunkSamples))));
  frames.push(...(await stream.flush()));
  return frames;
}

/** A model golden's stored FAP frames and their tolerance (tests/fixtures/golden/model-*.json). */
export interface FapGolden {
  outputFrameCount: number;
  faps: StoredArray;
  fapIds: number[];
  tolerance: { windowsAndFapsFromSamples: { relative: number; absolute: number } };
}

/** Largest |frame − golden| beyond the golden's tolerance, FAP units: ≤ 0 where every value is within it. */
export function goldenFapExcess(frames: ModelFrame[], golden: FapGolden): number {
  const { relative, absolute } = golden.tolerance.windowsAndFapsFromSamples;
  const expected = decodeArray(golden.faps);
  const actual = fapMatrix(frames, golden.fapIds);
  let worst = -Infinity;
  expected.forEach((value, i) => {
    worst = Math.max(worst, Math.abs(actual[i]! - value) - (relative * Math.abs(value) + absolute));
  });
  return worst;
}
