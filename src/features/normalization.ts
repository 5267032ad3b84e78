/**
 * Feature normalisation before the network, a port of `training/speechface_training/features/normalization.py`.
 *
 * Causal (per utterance, streaming-exact): exponentially weighted mean and variance, updated with the current
 * frame before normalising it, started from the sidecar's mean/std counted as `priorWeightSeconds` of audio.
 * Per frame t and feature, α = exp(−hop / (fs·timeConstantSeconds)), W_0 = priorWeightSeconds·fs/hop,
 * m_0 = prior mean, S_0 = prior std²·W_0:
 *   W_t = α·W_{t−1} + 1;  δ = x_t − m_{t−1};  m_t = m_{t−1} + δ/W_t;  S_t = α·S_{t−1} + δ·(x_t − m_t);
 *   y_t = (x_t − m_t) / max(sqrt(max(S_t, 0)/W_t), stdFloor).
 * Global: y_t = (x_t − mean) / max(std, stdFloor).
 */
import type { FeatureFrames } from './computeFeatures.ts';
import type { FeatureConfig } from './featureConfig.ts';
import { SpeechFaceError } from '../errors.ts';

function checkStatistic(values: ArrayLike<number>, name: string, dimension?: number): Float64Array {
  const array = Float64Array.from(values);
  if (!array.every(Number.isFinite) || (dimension !== undefined && array.length !== dimension)) {
    throw new SpeechFaceError(
      'INVALID_NORMALIZATION',
      `normalization ${name} must be ${dimension ?? 'n'} finite numbers, got ${array.length}`,
    );
  }
  return array;
}

function checkFrames(features: FeatureFrames, dimension: number): void {
  if (features.dimension !== dimension || features.data.length !== features.frames * dimension) {
    throw new SpeechFaceError(
      'INVALID_NORMALIZATION',
      `features must be [frames, ${dimension}], got [${features.frames}, ${features.dimension}] with ` +
        `${features.data.length} values`,
    );
  }
}

/** α = exp(−hop / (fs·timeConstantSeconds)): the weight a frame keeps after one hop. */
export function forgettingFactor(config: FeatureConfig): number {
  const hopSeconds = config.hopLengthSamples / config.sampleRateHz;
  return Math.exp(-hopSeconds / config.normalization.timeConstantSeconds);
}

/** Running statistics of the causal normaliser; a stream holds one, `reset()` returns it to the prior. */
export class CausalNormalizer {
  readonly dimension: number;
  private readonly config: FeatureConfig;
  private readonly priorMean: Float64Array;
  private readonly priorStd: Float64Array;
  private readonly alpha: number;
  /** W_t: effective number of frames behind the statistics (prior included). */
  private weight = 0;
  /** m_t [dimension], feature units. */
  private readonly mean: Float64Array;
  /** S_t [dimension], feature units² × frames. */
  private readonly scatter: Float64Array;

  constructor(config: FeatureConfig, priorMean: ArrayLike<number>, priorStd: ArrayLike<number>) {
    this.config = config;
    this.priorMean = checkStatistic(priorMean, 'mean');
    this.dimension = this.priorMean.length;
    this.priorStd = checkStatistic(priorStd, 'std', this.dimension);
    this.alpha = forgettingFactor(config);
    this.mean = new Float64Array(this.dimension);
    this.scatter = new Float64Array(this.dimension);
    this.reset();
  }

  /** Back to the prior: the state before the first frame of an utterance. */
  reset(): void {
    const { normalization, sampleRateHz, hopLengthSamples } = this.config;
    this.weight = (normalization.priorWeightSeconds * sampleRateHz) / hopLengthSamples;
    this.mean.set(this.priorMean);
    for (let d = 0; d < this.dimension; d++) this.scatter[d] = (this.priorStd[d] ?? 0) ** 2 * this.weight;
  }

  /** Normalise `features` [frames, dimension] in order, updating the statistics; returns a new array. */
  normalize(features: FeatureFrames): FeatureFrames {
    checkFrames(features, this.dimension);
    const { alpha, mean, scatter, dimension } = this;
    const floor = this.config.normalization.stdFloor;
    const data = new Float32Array(features.data.length);
    for (let t = 0; t < features.frames; t++) {
      this.weight = alpha * this.weight + 1;
      for (let d = 0; d < dimension; d++) {
        const index = t * dimension + d;
        const x = features.data[index] ?? 0;
        const previousMean = mean[d] ?? 0;
        const delta = x - previousMean;
        const currentMean = previousMean + delta / this.weight;
        const currentScatter = alpha * (scatter[d] ?? 0) + delta * (x - currentMean);
        mean[d] = currentMean;
        scatter[d] = currentScatter;
        data[index] = (x - currentMean) / Math.max(Math.sqrt(Math.max(currentScatter, 0) / this.weight), floor);
      }
    }
    return { frames: features.frames, dimension, data };
  }
}

/** Causal normalisation of a whole utterance from the prior (normalization.py `causal_normalize`, state=None). */
export function causalNormalize(
  features: FeatureFrames,
  config: FeatureConfig,
  priorMean: ArrayLike<number>,
  priorStd: ArrayLike<number>,
): FeatureFrames {
  return new CausalNormalizer(config, priorMean, priorStd).normalize(features);
}

/** (x − mean) / max(std, stdFloor) per feature (normalization.py `global_normalize`). */
export function globalNormalize(
  features: FeatureFrames,
  config: FeatureConfig,
  mean: ArrayLike<number>,
  std: ArrayLike<number>,
): FeatureFrames {
  const means = checkStatistic(mean, 'mean', features.dimension);
  const stds = checkStatistic(std, 'std', features.dimension);
  checkFrames(features, features.dimension);
  const floor = config.normalization.stdFloor;
  const data = new Float32Array(features.data.length);
  for (let i = 0; i < data.length; i++) {
    const d = i % features.dimension;
    data[i] = ((features.data[i] ?? 0) - (means[d] ?? 0)) / Math.max(stds[d] ?? 0, floor);
  }
  return { frames: features.frames, dimension: features.dimension, data };
}
