import { describe, expect, it } from 'vitest';
import { createFapValues } from '../../../src/fap/fapFrame.ts';
import type { ModelFrame } from '../../../src/inference/fapStream.ts';
import { FapTimeline } from '../../../src/inference/fapTimeline.ts';

function frame(index: number, jaw: number, rateHz = 25, start = 10): ModelFrame {
  const values = createFapValues();
  values[3] = jaw;
  return { index, time: start + index / rateHz, values };
}

describe('the FAP timeline', () => {
  it('interpolates linearly between the two frames around an instant', () => {
    const timeline = new FapTimeline([3], 1 / 25);
    timeline.add([frame(0, 0), frame(1, 100), frame(2, 50)]);
    const out = createFapValues();
    expect(timeline.sample(10 + 0.25 / 25, out)).toBe(true);
    expect(out[3]).toBeCloseTo(25, 4);
    expect(timeline.sample(10 + 1.5 / 25, out)).toBe(true);
    expect(out[3]).toBeCloseTo(75, 4);
  });

  it('gives the same value at an instant whatever the render rate that led there', () => {
    const frames = Array.from({ length: 50 }, (_, n) => frame(n, Math.sin(n) * 200));
    const valueAfterRendering = (stepSeconds: number): number => {
      const timeline = new FapTimeline([3], 1 / 25);
      timeline.add(frames);
      const out = createFapValues();
      for (let t = 10; t < 11; t += stepSeconds) timeline.sample(t, out);
      timeline.sample(11.01, out);
      return out[3]!;
    };
    expect(valueAfterRendering(1 / 144)).toBeCloseTo(valueAfterRendering(1 / 30), 6);
    expect(valueAfterRendering(1 / 30)).toBeCloseTo(Math.sin(25) * 200 * 0.75 + Math.sin(26) * 200 * 0.25, 3);
  });

  it('holds the last frame for one period, then reports no coverage', () => {
    const timeline = new FapTimeline([3], 1 / 25);
    timeline.add([frame(0, 40), frame(1, 80)]);
    const out = createFapValues();
    expect(timeline.sample(10 + 1.5 / 25, out)).toBe(true);
    expect(out[3]).toBe(80);
    expect(timeline.sample(10 + 2.5 / 25, out)).toBe(false);
    expect(timeline.sample(9.9, out)).toBe(false);
  });

  it('drops frames from an interrupt on, and lets a new utterance replace later frames', () => {
    const timeline = new FapTimeline([3], 1 / 25);
    timeline.add([frame(0, 1), frame(1, 2), frame(2, 3), frame(3, 4)]);
    timeline.truncateFrom(10 + 2 / 25);
    expect(timeline.lastTime).toBeCloseTo(10 + 1 / 25, 9);
    timeline.add([frame(0, 9, 25, 10 + 0.5 / 25)]);
    expect(timeline.size).toBe(2);
  });
});
