// The sidecar's smoothing, read at load: apart from the smoothing code (smoothing.ts), which only the analysis
// needs, so that loading a model does not pull it into the page's first chunk.
import { SpeechFaceError } from '../errors.ts';
import type { SmoothingConfig } from './sidecar.ts';

export interface MovingAverage {
  /** Odd count of model frames averaged around each frame; 1 = none. */
  frames: number;
}

/** Reads the sidecar's smoothing; `kind: "none"` is the identity. Throws MODEL_INCOMPATIBLE for anything else. */
export function parseSmoothing(config: SmoothingConfig): MovingAverage {
  if (config.kind === 'none') return { frames: 1 };
  if (config.kind !== 'linear_interpolation')
    throw new SpeechFaceError(
      'MODEL_INCOMPATIBLE',
      `smoothing.kind "${config.kind}" is not implemented by this runtime`,
    );
  const frames = config.parameters.movingAverageFrames ?? 1;
  if (typeof frames !== 'number' || !Number.isInteger(frames) || frames < 1 || frames % 2 === 0)
    throw new SpeechFaceError(
      'MODEL_INCOMPATIBLE',
      `smoothing.movingAverageFrames must be an odd integer >= 1, got ${JSON.stringify(frames)}`,
    );
  return { frames };
}
