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
  /**
   * Normalises raw frames `[frames, dimension]` in order into a new array of the same shape (a causal normaliser
   * also updates its running statistics).
   */
  normalize(frames: Float32Array): Float32Array;
  /** Back to the state before the first frame of a signal. */
  reset(): void;
}
