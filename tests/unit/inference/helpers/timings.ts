// Window timings and labelled feature frames shared by the context-window, sequence and timing tests.
import type { WindowTiming } from '../../../../src/inference/windowTiming.ts';

/** The paper preset: 8040 Hz, window 156, hop 90, 15 fps, 3 past + 2 future frames (windows 5 or 6 frames apart). */
export const PAPER_TIMING: WindowTiming = {
  sampleRateHz: 8040,
  windowSamples: 156,
  hopSamples: 90,
  outputFrameRateHz: 15,
  pastFrames: 3,
  futureFrames: 2,
};

/** The default preset: 16 kHz, window 400, hop 160 (10 ms), 25 fps, 25 past + 4 future (windows 4 frames apart). */
export const DEFAULT_TIMING: WindowTiming = {
  sampleRateHz: 16000,
  windowSamples: 400,
  hopSamples: 160,
  outputFrameRateHz: 25,
  pastFrames: 25,
  futureFrames: 4,
};

/** `[frames, 2]` features whose frame i is [i, −i]: a window's values name the frames it holds. */
export function labelledFeatures(frames: number): Float32Array {
  const features = new Float32Array(frames * 2);
  for (let i = 0; i < frames; i += 1) features.set([i, -i], i * 2);
  return features;
}
