// Whole-signal analysis: mono samples at any rate → the model's FAP frames. The same code as a live stream
// (resample, then FapStream push + flush), so the CLI, playback sources and the Python reference agree.
import { SpeechFaceError } from '../errors.ts';
import { resample } from '../audio/resample/resample.ts';
import { FapStream, type ModelFrame } from './fapStream.ts';
import type { FeatureNormalizer, StreamingFeatures } from './featureSource.ts';
import { createModelFeatures } from './modelFeatures.ts';
import type { LoadedModel } from './loadModel.ts';

/** Rates the resampler converts from, Hz (integers). */
export const MIN_INPUT_RATE_HZ = 8000;
export const MAX_INPUT_RATE_HZ = 96000;

/** Throws UNSUPPORTED_INPUT unless `samples` is finite mono audio in [−1, 1] at an integer rate the runtime takes. */
export function checkAudio(samples: Float32Array, sampleRateHz: number, label = 'the audio'): void {
  if (!(samples instanceof Float32Array))
    throw new SpeechFaceError('UNSUPPORTED_INPUT', `${label} must be a Float32Array of mono samples`);
  if (!Number.isInteger(sampleRateHz) || sampleRateHz < MIN_INPUT_RATE_HZ || sampleRateHz > MAX_INPUT_RATE_HZ)
    throw new SpeechFaceError(
      'UNSUPPORTED_INPUT',
      `${label} has sample rate ${sampleRateHz} Hz; give an integer rate from ${MIN_INPUT_RATE_HZ} to ${MAX_INPUT_RATE_HZ} Hz`,
    );
  for (let i = 0; i < samples.length; i += 1) {
    const sample = samples[i]!;
    if (!Number.isFinite(sample) || Math.abs(sample) > 1.001)
      throw new SpeechFaceError(
        'UNSUPPORTED_INPUT',
        `${label}: sample ${i} is ${sample}, outside [-1, 1] (scale integer PCM by its full scale, remove NaN)`,
      );
  }
}

export interface AnalyzeOptions {
  /** Feature code to use instead of the model's own (tests). */
  features?: { features: StreamingFeatures; normalizer: FeatureNormalizer };
}

/** Creates the live/batch FAP stream for a model, with the feature code its sidecar asks for. */
export function createFapStream(model: LoadedModel, options: AnalyzeOptions = {}): FapStream {
  const { features, normalizer } = options.features ?? createModelFeatures(model.sidecar);
  return new FapStream(model, features, normalizer);
}

/** All model frames of `samples` (mono, `[N]`, any supported rate), times in seconds from the first sample. */
export async function analyzeAudio(
  model: LoadedModel,
  samples: Float32Array,
  sampleRateHz: number,
  options: AnalyzeOptions = {},
): Promise<ModelFrame[]> {
  checkAudio(samples, sampleRateHz);
  const modelRateHz = model.timing.sampleRateHz;
  const atModelRate = sampleRateHz === modelRateHz ? samples : resample(samples, sampleRateHz, modelRateHz);
  const stream = createFapStream(model, options);
  const frames = await stream.push(atModelRate);
  frames.push(...(await stream.flush()));
  return frames;
}
