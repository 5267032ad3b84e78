import { describe, expect, it } from 'vitest';
import { createFapValues, type FapValues } from '../../../src/fap/fapFrame.ts';
import { parseSmoothing, smoothFrames, StreamingSmoother } from '../../../src/inference/smoothing.ts';

function track(values: number[]): FapValues[] {
  return values.map((value) => {
    const frame = createFapValues();
    frame[3] = value;
    return frame;
  });
}

describe('smoothing', () => {
  it('averages three frames centred on each, repeating the edges', () => {
    const smoothed = smoothFrames(track([0, 3, 6, 30]), [3], { frames: 3 });
    const expected = [1, 3, 13, 22];
    smoothed.forEach((frame, n) => expect(frame[3]).toBeCloseTo(expected[n]!, 5));
  });

  it('streams to exactly the batch result once flushed', () => {
    const values = Array.from({ length: 40 }, (_, n) => Math.sin(n) * 100);
    const batch = smoothFrames(track(values), [3], { frames: 5 });
    const smoother = new StreamingSmoother([3], { frames: 5 });
    const streamed = [...track(values).flatMap((frame) => smoother.push(frame)), ...smoother.flush()];
    expect(streamed.length).toBe(batch.length);
    streamed.forEach((frame, n) => expect(frame[3]).toBeCloseTo(batch[n]![3]!, 4));
  });

  it('refuses an even window or an unknown kind with a typed error', () => {
    expect(() => parseSmoothing({ kind: 'linear_interpolation', parameters: { movingAverageFrames: 2 } })).toThrow(
      /MODEL_INCOMPATIBLE.*odd integer/,
    );
    expect(() => parseSmoothing({ kind: 'kalman', parameters: {} })).toThrow(/MODEL_INCOMPATIBLE.*kalman/);
  });
});
