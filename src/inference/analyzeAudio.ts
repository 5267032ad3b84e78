// Whole-signal analysis: mono samples at any rate → the model's FAP frames. The same code as a live stream
// (resample, then FapStream push + flush), so the CLI, playback sources and the Python reference agree. The signal
// goes through in blocks of ANALYSIS_BLOCK_SAMPLES: memory stays bounded whatever its length (an hour of audio
// would otherwise make gigabytes of context windows and one huge inference batch). What comes out is clamped to
// FAP_LIMITS; `analyzeRawBlocks` is the same before the clamp.
import { checkSamples } from '../features/checkSamples.ts';
import { clampToFapLimits } from '../fap/fapLimits.ts';
import { StreamingResampler } from '../audio/resample/StreamingResampler.ts';
import { FapStream, type ModelFrame } from './fapStream.ts';
import type { FeatureNormalizer, StreamingFeatures } from './featureSource.ts';
import { createModelFeatures } from './modelFeatures.ts';
import type { LoadedModel } from './loadModel.ts';

/** Test seams, not part of the public `analyzeAudio` (src/index.ts types it without them). */
export interface AnalyzeOptions {
  /** Feature code to use instead of the model's own (tests with tiny models). */
  features?: { features: StreamingFeatures; normalizer: FeatureNormalizer };
}

/** Creates the live/batch FAP stream for a model, with the feature code its sidecar asks for. */
export function createFapStream(model: LoadedModel, options: AnalyzeOptions = {}): FapStream {
  const { features, normalizer } = options.features ?? createModelFeatures(model.sidecar);
  return new FapStream(model, features, normalizer);
}

/** Input samples analysed per step (4.1 s at 16 kHz): bounds the windows and the inference batch of one step. */
export const ANALYSIS_BLOCK_SAMPLES = 1 << 16;

type BlockOptions = AnalyzeOptions & { label?: string; blockSamples?: number };

/**
 * The model frames of a signal given in blocks (any lengths, mono at `sampleRateHz`), yielded as they complete,
 * each clamped to FAP_LIMITS (what a user gets: the CLI, `analyzeAudio`): memory stays bounded by the block size,
 * not the signal's length. Each block is checked as it comes (a bad sample is named by its index in the whole
 * signal); the frames equal `analyzeAudio` on the concatenation.
 */
export async function* analyzeBlocks(
  model: LoadedModel,
  blocks: Iterable<Float32Array> | AsyncIterable<Float32Array>,
  sampleRateHz: number,
  options: BlockOptions = {},
): AsyncGenerator<ModelFrame[]> {
  for await (const frames of analyzeRawBlocks(model, blocks, sampleRateHz, options)) {
    for (const frame of frames) clampToFapLimits(frame.values);
    yield frames;
  }
}

/**
 * `analyzeBlocks` before the clamp: the network's decoded, smoothed frames as the Python reference gives them
 * (the parity goldens compare these).
 */
export async function* analyzeRawBlocks(
  model: LoadedModel,
  blocks: Iterable<Float32Array> | AsyncIterable<Float32Array>,
  sampleRateHz: number,
  options: BlockOptions = {},
): AsyncGenerator<ModelFrame[]> {
  const { label = 'the audio', blockSamples = ANALYSIS_BLOCK_SAMPLES } = options;
  checkSamples(new Float32Array(0), { sampleRateHz, label });
  const modelRateHz = model.timing.sampleRateHz;
  const resampler = sampleRateHz === modelRateHz ? undefined : new StreamingResampler(sampleRateHz, modelRateHz);
  const scratch = new Float32Array(
    resampler ? resampler.maxOutputLength(blockSamples) + resampler.maxFlushLength() : 0,
  );
  const stream = createFapStream(model, options);
  let received = 0;
  for await (const block of blocks) {
    checkSamples(block, { sampleRateHz, checkRange: true, firstIndex: received, label });
    received += block.length;
    for (let start = 0; start < block.length; start += blockSamples) {
      const piece = block.subarray(start, start + blockSamples);
      yield await stream.push(resampler ? scratch.subarray(0, resampler.process(piece, scratch)) : piece);
    }
  }
  if (resampler) yield await stream.push(scratch.subarray(0, resampler.flush(scratch)));
  yield await stream.flush();
}

/**
 * All model frames of `samples` (mono, `[N]`, any supported rate), times in seconds from the first sample, each
 * clamped to FAP_LIMITS.
 */
export async function analyzeAudio(
  model: LoadedModel,
  samples: Float32Array,
  sampleRateHz: number,
  options: AnalyzeOptions & { blockSamples?: number } = {},
): Promise<ModelFrame[]> {
  const frames = await analyzeRawAudio(model, samples, sampleRateHz, options);
  for (const frame of frames) clampToFapLimits(frame.values);
  return frames;
}

/** `analyzeAudio` before the clamp (see `analyzeRawBlocks`). */
export async function analyzeRawAudio(
  model: LoadedModel,
  samples: Float32Array,
  sampleRateHz: number,
  options: AnalyzeOptions & { blockSamples?: number } = {},
): Promise<ModelFrame[]> {
  checkSamples(samples, { sampleRateHz, checkRange: true, label: 'the audio' }); // all of it first: a bad sample fails before any inference
  const frames: ModelFrame[] = [];
  for await (const ready of analyzeRawBlocks(model, [samples], sampleRateHz, options)) frames.push(...ready);
  return frames;
}
