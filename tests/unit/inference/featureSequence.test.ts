import { describe, expect, it } from 'vitest';
import { assembleContextWindows, windowFrameCount } from '../../../src/inference/contextWindows.ts';
import { StreamingFeatureSequence, type FeatureSegment } from '../../../src/inference/featureSequence.ts';
import { featureFrameCount, outputFrameCount, type WindowTiming } from '../../../src/inference/windowTiming.ts';
import { DEFAULT_TIMING, labelledFeatures, PAPER_TIMING as UNEVEN_TIMING } from './helpers/timings.ts';

const dimension = 2;

/** The windows a segment's outputs stand for: frames [p·step, p·step + T) of its run, `[outputs, T, dimension]`. */
function segmentWindows(segment: FeatureSegment, timing: WindowTiming, step: number): Float32Array {
  const size = windowFrameCount(timing) * dimension;
  const windows = new Float32Array(segment.outputs * size);
  for (let p = 0; p < segment.outputs; p += 1)
    windows.set(segment.frames.subarray(p * step * dimension, p * step * dimension + size), p * size);
  return windows;
}

/**
 * Streams `samples` worth of labelled frames, taking every `takeEvery` frames; returns the segments in order. With
 * `release`, each take's segments are copied and their buffers given back (as after their inference) at once.
 */
function streamSegments(
  timing: WindowTiming,
  step: number,
  samples: number,
  takeEvery: number,
  release = false,
): FeatureSegment[] {
  const frames = featureFrameCount(samples, timing);
  const features = labelledFeatures(frames);
  const stream = new StreamingFeatureSequence(timing, dimension, step);
  const segments: FeatureSegment[] = [];
  const take = (taken: FeatureSegment[]): void => {
    segments.push(...(release ? taken.map((segment) => ({ ...segment, frames: segment.frames.slice() })) : taken));
    if (release) stream.release(taken);
  };
  for (let i = 0; i < frames; i += 1) {
    stream.push(features.subarray(i * dimension, (i + 1) * dimension));
    if (i % takeEvery === 0) take(stream.takeReady().segments);
  }
  take(stream.takeReady(outputFrameCount(samples, timing)).segments);
  return segments;
}

/** Every window of a whole signal of `samples` samples, labelled frames: `[outputFrames, T, dimension]`. */
function batchWindows(timing: WindowTiming, samples: number): Float32Array {
  const features = labelledFeatures(featureFrameCount(samples, timing));
  return assembleContextWindows(features, dimension, outputFrameCount(samples, timing), timing);
}

function concatenated(parts: Float32Array[]): Float32Array {
  const whole = new Float32Array(parts.reduce((sum, part) => sum + part.length, 0));
  parts.reduce((offset, part) => (whole.set(part, offset), offset + part.length), 0);
  return whole;
}

describe('the sequence model input', () => {
  it('streams to runs of frames whose slices are exactly the batch windows, once flushed', () => {
    const samples = 16000 * 7 + 123;
    const segments = streamSegments(DEFAULT_TIMING, 4, samples, 7);
    const batch = batchWindows(DEFAULT_TIMING, samples);
    expect(concatenated(segments.map((segment) => segmentWindows(segment, DEFAULT_TIMING, 4)))).toEqual(batch);
  });

  it('gives the batch windows when each run is written into a buffer given back by an earlier take', () => {
    const samples = 16000 * 5 + 77;
    const batch = batchWindows(DEFAULT_TIMING, samples);
    for (const takeEvery of [1, 7, 40]) {
      const segments = streamSegments(DEFAULT_TIMING, 4, samples, takeEvery, true);
      expect(concatenated(segments.map((segment) => segmentWindows(segment, DEFAULT_TIMING, 4)))).toEqual(batch);
    }
  });

  it('gives each run windowFrames + framesPerOutput·(outputs − 1) frames, outputs following on', () => {
    const segments = streamSegments(DEFAULT_TIMING, 4, 16000 * 3, 50);
    let next = 0;
    for (const segment of segments) {
      expect(segment.firstOutputFrame).toBe(next);
      expect(segment.frameCount).toBe(windowFrameCount(DEFAULT_TIMING) + 4 * (segment.outputs - 1));
      expect(segment.frames.length).toBe(segment.frameCount * dimension);
      next += segment.outputs;
    }
    expect(next).toBe(outputFrameCount(16000 * 3, DEFAULT_TIMING));
  });

  it('puts every output frame of one take into one run where the windows are evenly spaced', () => {
    const segments = streamSegments(DEFAULT_TIMING, 4, 16000 * 3, 1_000_000);
    expect(segments.length).toBe(1); // nothing is ready at the first take; everything at flush
  });

  it('starts a new run where the spacing breaks, still giving exactly the batch windows', () => {
    const samples = 8040 * 5;
    const segments = streamSegments(UNEVEN_TIMING, 6, samples, 1_000_000);
    const batch = batchWindows(UNEVEN_TIMING, samples);
    expect(segments.length).toBeGreaterThan(2);
    expect(concatenated(segments.map((segment) => segmentWindows(segment, UNEVEN_TIMING, 6)))).toEqual(batch);
  });
});
