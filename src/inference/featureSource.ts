// What the FAP stream needs from the feature code (src/features/): a streaming extractor of raw feature frames and
// a normaliser. Kept as interfaces so the stream is tested on its own and the feature code can evolve behind them.

export interface StreamingFeatures {
  /** Feature values per frame. */
  readonly dimension: number;
  /** Appends samples at the model's rate; returns the frames now complete, `[frames, dimension]` row-major. */
  push(samples: Float32Array): Float32Array;
  /** End of the signal: the frames still owed (none, for an unpadded framing), `[frames, dimension]`. */
  flush(): Float32Array;
  /** Forget everything: the next sample is sample 0 of a new signal. */
  reset(): void;
}

export interface FeatureNormalizer {
  /** Normalises one raw frame `[dimension]` in place (a causal normaliser also updates its running statistics). */
  normalizeInPlace(frame: Float32Array): void;
  reset(): void;
}

/** `(x − mean) / std` per dimension: the sidecar's `normalization.kind = "global"`. */
export function createGlobalNormalizer(mean: Float32Array, std: Float32Array): FeatureNormalizer {
  return {
    normalizeInPlace(frame) {
      for (let d = 0; d < frame.length; d += 1) frame[d] = (frame[d]! - mean[d]!) / std[d]!;
    },
    reset() {},
  };
}
