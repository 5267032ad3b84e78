import { describe, expect, it } from 'vitest';
import { assembleContextWindows, StreamingContextWindows } from '../../../src/inference/contextWindows.ts';
import { featureFrameCount, outputFrameCount } from '../../../src/inference/windowTiming.ts';
import { labelledFeatures, PAPER_TIMING as timing } from './helpers/timings.ts';

const dimension = 2;

describe('context windows', () => {
  it('hold frames c_n − 3 … c_n + 2, clamped at the first frame', () => {
    const windows = assembleContextWindows(labelledFeatures(40), dimension, 2, timing);
    // n = 0: c = −1 → frames −4..1 clamped → 0 0 0 0 0 1; n = 1: c = 5 → 2..7.
    expect(Array.from(windows.subarray(0, 12)).filter((_, k) => k % 2 === 0)).toEqual([0, 0, 0, 0, 0, 1]);
    expect(Array.from(windows.subarray(12, 24)).filter((_, k) => k % 2 === 0)).toEqual([2, 3, 4, 5, 6, 7]);
  });

  it('repeat the last frame at the end of the signal', () => {
    const samples = 8040; // 1 s: 88 feature frames, 15 output frames; n = 14 has c = 83, needs up to 85
    const frames = featureFrameCount(samples, timing);
    const windows = assembleContextWindows(
      labelledFeatures(frames),
      dimension,
      outputFrameCount(samples, timing),
      timing,
    );
    const last = Array.from(windows.subarray(14 * 12, 15 * 12)).filter((_, k) => k % 2 === 0);
    expect(last).toEqual([80, 81, 82, 83, 84, 85]);
    const short = assembleContextWindows(labelledFeatures(84), dimension, 15, timing);
    expect(Array.from(short.subarray(14 * 12, 15 * 12)).filter((_, k) => k % 2 === 0)).toEqual([
      80, 81, 82, 83, 83, 83,
    ]);
  });

  it('stream to exactly the batch windows, whatever the pushes, once flushed', () => {
    const frames = 500;
    const features = labelledFeatures(frames);
    const total = outputFrameCount(frames * 90 + 66, timing);
    const batch = assembleContextWindows(features, dimension, total, timing);
    const stream = new StreamingContextWindows(timing, dimension);
    const parts: Float32Array[] = [];
    for (let i = 0; i < frames; i += 1) {
      stream.push(features.subarray(i * dimension, (i + 1) * dimension));
      if (i % 3 === 0) parts.push(stream.takeReady().windows);
    }
    parts.push(stream.takeReady(total).windows);
    const streamed = new Float32Array(parts.reduce((sum, part) => sum + part.length, 0));
    let offset = 0;
    for (const part of parts) {
      streamed.set(part, offset);
      offset += part.length;
    }
    expect(stream.emittedOutputFrames).toBe(total);
    expect(Array.from(streamed)).toEqual(Array.from(batch));
  });
});
