import { describe, expect, it } from 'vitest';
import {
  centreFeatureFrame,
  featureFrameCount,
  outputFrameCount,
  readyOutputFrameCount,
  roundHalfEven,
  windowLookaheadSeconds,
} from '../../../src/inference/windowTiming.ts';
import { PAPER_TIMING as paper } from './helpers/timings.ts';

describe('frame timing', () => {
  it('counts feature frames without padding', () => {
    expect(featureFrameCount(155, paper)).toBe(0);
    expect(featureFrameCount(156, paper)).toBe(1);
    expect(featureFrameCount(156 + 89, paper)).toBe(1);
    expect(featureFrameCount(156 + 90, paper)).toBe(2);
  });

  it('rounds half to even like Python', () => {
    expect([0.5, 1.5, 2.5, -0.5, -1.5, 2.4999, 2.5001].map(roundHalfEven)).toEqual([0, 2, 2, 0, -2, 2, 3]);
  });

  it('centres output frame n on round((n/15·8040 − 78)/90)', () => {
    // n = 0: (0 − 78)/90 = −0.87 → −1; n = 1: (536 − 78)/90 = 5.09 → 5; n = 2: (1072 − 78)/90 = 11.04 → 11.
    expect([0, 1, 2, 10].map((n) => centreFeatureFrame(n, paper))).toEqual([-1, 5, 11, 59]);
  });

  it('gives one output frame per 1/15 s that starts inside the signal', () => {
    expect(outputFrameCount(100, paper)).toBe(0); // shorter than one window
    expect(outputFrameCount(8040, paper)).toBe(15);
    expect(outputFrameCount(8041, paper)).toBe(16);
  });

  it('declares a frame ready exactly when its last future feature frame exists', () => {
    for (let frames = 0; frames < 200; frames += 1) {
      const ready = readyOutputFrameCount(frames, paper);
      if (ready > 0) expect(centreFeatureFrame(ready - 1, paper) + paper.futureFrames).toBeLessThanOrEqual(frames - 1);
      expect(centreFeatureFrame(ready, paper) + paper.futureFrames).toBeGreaterThan(frames - 1);
    }
  });

  it('states the look-ahead of the context window in seconds', () => {
    expect(windowLookaheadSeconds(paper)).toBeCloseTo((2 * 90 + 78) / 8040, 12);
  });
});
