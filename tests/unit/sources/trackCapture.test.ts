// The track capture's algorithmic latency (what `latency.algorithmicSeconds` reports while it runs), against the
// capture worklet's.
import { describe, expect, it } from 'vitest';
import { resamplerLatencySeconds } from '../../../src/audio/resample/resamplerDesign.ts';
import type { ModelInfo } from '../../../src/inference/loadModel.ts';
import { liveAlgorithmicSeconds } from '../../../src/sources/liveCapture.ts';
import { trackAlgorithmicSeconds } from '../../../src/sources/trackCapture.ts';

/** A model that looks 52.5 ms ahead at 16 kHz (what the latency reads of it). */
const MODEL = { sidecar: { lookaheadSeconds: 0.0525 }, timing: { sampleRateHz: 16_000 } } as unknown as ModelInfo;

describe('the track capture’s algorithmic latency', () => {
  it('counts the Worker’s 2 ms wake where the worklet counts a 128-sample render quantum', () => {
    // Not the 10 ms AudioData frame: its share of the delay (0-10 ms) depends on how the frames fall, and the figure
    // is a floor.
    const extra = trackAlgorithmicSeconds(MODEL, 48_000) - liveAlgorithmicSeconds(MODEL, 48_000);
    expect(extra).toBeCloseTo(0.002 - 128 / 48_000, 12);
  });

  it('takes the resampler’s delay at the track’s rate', () => {
    const difference = trackAlgorithmicSeconds(MODEL, 44_100) - trackAlgorithmicSeconds(MODEL, 48_000);
    const resamplers = resamplerLatencySeconds(44_100, 16_000) - resamplerLatencySeconds(48_000, 16_000);
    expect(resamplers).not.toBe(0);
    expect(difference).toBeCloseTo(resamplers, 12);
  });
});
