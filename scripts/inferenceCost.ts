// The inference cost of a model, measured the same way in Node and in a browser page (scripts/bench-inference.ts runs
// it in both): milliseconds per output frame of onnxruntime-web (wasm) on random normalised inputs, for the batch
// model at 1, 25 and 100 windows per call, for the sequence model (docs/contract.md) and for the streaming model
// carrying its state from call to call (as a live stream does) at 1, 25 and 100 output frames per call. Each figure is the median, over groups of 10 calls, of the group's wall time / its frames (the
// median, because the machine is shared: the tail measures the neighbours).
import { loadModel, type LoadedModel, type ModelSource } from '../src/inference/loadModel.ts';

export interface InferenceCostRow {
  model: 'batch' | 'sequence' | 'streaming';
  /** Output frames per call. */
  framesPerCall: number;
  /** Median ms per output frame. */
  msPerFrame: number;
  /** 10th percentile ms per output frame: the cost with the least interference from other processes. */
  msPerFrameP10: number;
  calls: number;
}

const FRAMES_PER_CALL = [1, 25, 100] as const;

function random(length: number, seed: number): Float32Array {
  const values = new Float32Array(length);
  let state = seed;
  for (let i = 0; i < length; i += 1) {
    state = (state * 1664525 + 1013904223) >>> 0;
    values[i] = state / 2 ** 31 - 1;
  }
  return values;
}

/** Calls timed together: a browser's clock may step by 0.1 ms, longer than one small call. */
const CALLS_PER_SAMPLE = 10;

async function medianMsPerFrame(
  run: () => Promise<unknown>,
  frames: number,
  budgetMs: number,
): Promise<[number, number, number]> {
  // Warm-up: the session's buffers, and the engine's optimised wasm code (tiered up in the background while it runs).
  const warming = performance.now();
  for (let i = 0; i < 20 || performance.now() - warming < budgetMs / 2; i += 1) await run();
  const times: number[] = [];
  const started = performance.now();
  while (times.length < 15 || (performance.now() - started < budgetMs && times.length < 1000)) {
    const begin = performance.now();
    for (let call = 0; call < CALLS_PER_SAMPLE; call += 1) await run();
    times.push((performance.now() - begin) / (frames * CALLS_PER_SAMPLE));
  }
  times.sort((a, b) => a - b);
  const quantile = (q: number): number => times[Math.floor(times.length * q)]!;
  return [quantile(0.5), quantile(0.1), times.length * CALLS_PER_SAMPLE];
}

/** Costs of the batch, sequence and streaming models of `source` (whose sidecar names all three); `budgetMs` of
 * calls per row. */
export async function inferenceCost(source: ModelSource, budgetMs = 1500): Promise<InferenceCostRow[]> {
  const rows: InferenceCostRow[] = [];
  const models: [InferenceCostRow['model'], LoadedModel][] = [
    ['batch', await loadModel(source, { numThreads: 1, batchModelOnly: true })],
    ['sequence', await loadModel(source, { numThreads: 1, noStreamingModel: true })],
    ['streaming', await loadModel(source, { numThreads: 1 })],
  ];
  try {
    for (const [kind, model] of models) {
      const dimension = model.sidecar.featureDimension;
      const windowFrames = model.timing.pastFrames + 1 + model.timing.futureFrames;
      for (const frames of FRAMES_PER_CALL) {
        let run: () => Promise<unknown>;
        if (kind === 'batch') {
          const windows = random(frames * windowFrames * dimension, frames);
          run = () => model.run(windows, frames);
        } else {
          const step = model.sequenceFramesPerOutput;
          if (!model.runSequence || !step) throw new Error(`the source loaded no ${kind} model`);
          const length = windowFrames + step * (frames - 1);
          const input = random(length * dimension, frames);
          // The streaming model keeps its state from the first call on: each later call computes the new frames.
          const carry = { state: undefined as unknown };
          run = () => model.runSequence!(input, length, kind === 'streaming' ? carry : undefined);
        }
        const [msPerFrame, msPerFrameP10, calls] = await medianMsPerFrame(run, frames, budgetMs);
        rows.push({ model: kind, framesPerCall: frames, msPerFrame, msPerFrameP10, calls });
      }
    }
  } finally {
    for (const [, model] of models) await model.dispose();
  }
  return rows;
}
