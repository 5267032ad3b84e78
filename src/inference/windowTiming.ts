// Which feature frames an output frame sees (docs/contract.md, "Timing"). Pure integer arithmetic shared by the
// batch and streaming paths, so both give the same windows.

export interface FeatureTiming {
  /** Model sample rate, Hz. */
  sampleRateHz: number;
  /** Analysis window, samples. */
  windowSamples: number;
  /** Hop between feature frames, samples. */
  hopSamples: number;
}

export interface WindowTiming extends FeatureTiming {
  pastFrames: number;
  futureFrames: number;
  /** Output (model) frame rate, Hz. */
  outputFrameRateHz: number;
}

/** Feature frames in a signal of `sampleCount` samples: no padding, `max(0, floor((N − window)/hop) + 1)`. */
export function featureFrameCount(sampleCount: number, timing: FeatureTiming): number {
  if (sampleCount < timing.windowSamples) return 0;
  return Math.floor((sampleCount - timing.windowSamples) / timing.hopSamples) + 1;
}

/**
 * Python's `round` (half to even), so that frame indices agree with training/speechface_training/runtime.py
 * exactly even where the centre falls half-way between two feature frames.
 */
export function roundHalfEven(value: number): number {
  const floor = Math.floor(value);
  const fraction = value - floor;
  if (fraction > 0.5) return floor + 1;
  if (fraction < 0.5) return floor;
  return floor % 2 === 0 ? floor : floor + 1;
}

/** `c_n`, the unclamped centre feature frame of output frame `n` (may be negative near the start). */
export function centreFeatureFrame(outputFrame: number, timing: WindowTiming): number {
  const timeSamples = (outputFrame / timing.outputFrameRateHz) * timing.sampleRateHz;
  return roundHalfEven((timeSamples - timing.windowSamples / 2) / timing.hopSamples);
}

/**
 * Output frames of a whole signal: every `n` whose time `n / frameRate` lies inside the signal
 * (`t_n < N / sampleRate`), none when the signal has no feature frame.
 */
export function outputFrameCount(sampleCount: number, timing: WindowTiming): number {
  if (featureFrameCount(sampleCount, timing) === 0) return 0;
  return Math.ceil((sampleCount / timing.sampleRateHz) * timing.outputFrameRateHz - 1e-9);
}

/** Output frames a stream may emit while it holds `frameCount` feature frames (before `flush`). */
export function readyOutputFrameCount(frameCount: number, timing: WindowTiming): number {
  // Frame n is ready when c_n + futureFrames <= frameCount - 1; c_n is non-decreasing in n.
  let low = 0;
  const lastUsefulSample = (frameCount + 1) * timing.hopSamples + timing.windowSamples;
  let high = Math.ceil((lastUsefulSample * timing.outputFrameRateHz) / timing.sampleRateHz) + 2;
  while (low < high) {
    const middle = (low + high) >>> 1;
    if (centreFeatureFrame(middle, timing) + timing.futureFrames <= frameCount - 1) low = middle + 1;
    else high = middle;
  }
  return low;
}

/** Seconds of audio after an output frame's time that its window needs (the model's look-ahead). */
export function windowLookaheadSeconds(timing: WindowTiming): number {
  return (timing.futureFrames * timing.hopSamples + timing.windowSamples / 2) / timing.sampleRateHz;
}

/** Feature frames per context window: past + 1 + future. */
export function windowFrameCount(timing: WindowTiming): number {
  return timing.pastFrames + 1 + timing.futureFrames;
}
