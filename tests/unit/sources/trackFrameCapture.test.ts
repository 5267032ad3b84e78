// The track capture's chunker in Node, on frames that stand in for AudioData: how it stamps the stream on the
// context clock (the browser test checks its chunks against the capture worklet's, sample for sample).
import { describe, expect, it } from 'vitest';
import type { CaptureMessage } from '../../../src/audio/captureProtocol.ts';
import { TrackFrameChunker } from '../../../src/sources/trackFrameCapture.ts';

const RATE_HZ = 16_000;
/** 10 ms frames, as Chromium's microphone gives. */
const FRAME_SAMPLES = 160;
/** No resampling (16 kHz in and out), 40 ms chunks. */
const PLAN = { targetRateHz: RATE_HZ, chunkSamples: [640], repeatFrom: 0 };

/**
 * Frame k of a ramp: sample i of the stream is i / 1e6, so a chunk's samples say which input samples it holds; its
 * timestamp (µs) is where it starts, shifted by `jitterUs`.
 */
function frame(k: number, jitterUs = 0): AudioData {
  return {
    numberOfFrames: FRAME_SAMPLES,
    numberOfChannels: 1,
    sampleRate: RATE_HZ,
    timestamp: (k * FRAME_SAMPLES * 1e6) / RATE_HZ + jitterUs,
    copyTo: (destination: Float32Array) => {
      for (let i = 0; i < FRAME_SAMPLES; i += 1) destination[i] = (k * FRAME_SAMPLES + i) / 1e6;
    },
  } as unknown as AudioData;
}

/**
 * Pushes frames at the given arrival times (context seconds), collecting the chunks: frame k, or `frames[k]` where
 * given (frames lost on the way are left out of it).
 */
function chunksFor(arrivals: number[], frames?: AudioData[]): CaptureMessage[] {
  let now = 0;
  const messages: CaptureMessage[] = [];
  const chunker = new TrackFrameChunker(
    PLAN,
    () => now,
    (message) => messages.push({ ...message, samples: message.samples.slice() }),
  );
  arrivals.forEach((time, k) => {
    now = time;
    chunker.push(frames?.[k] ?? frame(k));
  });
  return messages;
}

/** The ramp indices the chunks hold, in order (a zero as -1, for silence). */
function rampOf(messages: CaptureMessage[]): number[] {
  return messages.flatMap((message) =>
    [...message.samples].map((value) => (value === 0 ? -1 : Math.round(value * 1e6))),
  );
}

/** The chunker's backlog after `count` frames, frame k arriving `lateSeconds(k)` after its last sample. */
function backlogAfter(count: number, lateSeconds: (k: number) => number): number {
  let now = 0;
  const chunker = new TrackFrameChunker(
    PLAN,
    () => now,
    () => undefined,
  );
  for (let k = 0; k < count; k += 1) {
    now = 0.01 * (k + 1) + lateSeconds(k);
    chunker.push(frame(k));
  }
  return chunker.backlogSeconds();
}

describe('the track capture chunker', () => {
  it('stamps sample 0 so that no frame of the first chunk arrived before its last sample', () => {
    // The first two frames were queued (they come at once, at 0.1 s), the next ones on time.
    const [first] = chunksFor([0.1, 0.1, 0.11, 0.12]);
    expect(first!.captureStartTime).toBeCloseTo(0.12 - 0.04, 9);
  });

  it('drops the first samples of a frame that comes before its stamp, as many as it is early', () => {
    // The first chunk's frames all came 15 ms late (sample 0 stamped at 0.015 s), then one comes on time.
    const messages = chunksFor([0.025, 0.035, 0.045, 0.055, 0.055, 0.065, 0.075, 0.085, 0.095]);
    expect(messages[0]!.captureStartTime).toBeCloseTo(0.015, 9);
    // Frame 4 (stream 40-50 ms, stamped to end at 0.065 s) arrived at 0.055 s, 10 ms early: all of it is dropped.
    const second = messages[1]!.samples;
    expect(second[0]).toBeCloseTo((5 * FRAME_SAMPLES) / 1e6, 9);
    expect(messages[1]!.firstSample).toBe(640);
  });

  it('keeps every sample of frames that come after their stamp, however late', () => {
    const messages = chunksFor([0.01, 0.02, 0.03, 0.04, 0.09, 0.1, 0.11, 0.12]);
    const samples = messages.flatMap((message) => [...message.samples]);
    expect(samples.map((value, i) => Math.round(value * 1e6) - i)).toEqual(new Array(1280).fill(0));
  });

  it('fills a frame that never came with zeros of its length, so that the samples after it stay on the clock', () => {
    // Frame 2 was lost (its timestamp never comes); each frame arrives when its last sample is due.
    const kept = [0, 1, 3, 4, 5, 6, 7, 8].map((k) => frame(k));
    const messages = chunksFor([0.01, 0.02, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09], kept);
    expect(messages).toHaveLength(2);
    const expected = Array.from({ length: 1280 }, (_, i) => ((i >= 320 && i < 480) || i === 0 ? -1 : i));
    expect(rampOf(messages)).toEqual(expected);
    // Sample 0 stays stamped at 0 s: sample n of the stream is at n / 16 kHz, frame 8 (80-90 ms) where it belongs.
    expect(messages[1]!.captureStartTime).toBeCloseTo(0, 9);
    expect(messages[1]!.firstSample).toBe(640);
  });

  it('fills nothing where timestamps move by less than half a frame', () => {
    const jitter = [0, 4000, -4000, 3000, -2000, 4900, 0, 0];
    const messages = chunksFor(
      jitter.map((_, k) => 0.01 * (k + 1)),
      jitter.map((us, k) => frame(k, us)),
    );
    expect(rampOf(messages)).toEqual(Array.from({ length: 1280 }, (_, i) => (i === 0 ? -1 : i)));
  });

  it('fills nothing across a gap longer than 10 s, following the timestamps from the frame after it', () => {
    const late = 11_000_000;
    const frames = [0, 1, 2, 3, 4, 5, 6, 7].map((k) => frame(k, k >= 2 ? late : 0));
    const messages = chunksFor(
      frames.map((_, k) => 0.01 * (k + 1)),
      frames,
    );
    expect(rampOf(messages)).toEqual(Array.from({ length: 1280 }, (_, i) => (i === 0 ? -1 : i)));
  });

  it('fills nothing for the frames dropped while the context did not run', () => {
    const messages: CaptureMessage[] = [];
    let now = 0;
    const chunker = new TrackFrameChunker(
      PLAN,
      () => now,
      (message) => messages.push({ ...message, samples: message.samples.slice() }),
    );
    // 3 s of frames after frame 1 came while the context was suspended (its clock stood still): the reader dropped them.
    for (let k = 0; k < 8; k += 1) {
      if (k === 2) chunker.forgetTimestamps();
      now = 0.01 * (k + 1);
      chunker.push(frame(k, k >= 2 ? 3_000_000 : 0));
    }
    expect(rampOf(messages)).toEqual(Array.from({ length: 1280 }, (_, i) => (i === 0 ? -1 : i)));
  });

  it('takes frames that all come later than the first ones, for seconds, for no backlog', () => {
    // 1 s of frames as they end, then 5 s of frames each 6 ms after its end (the delivery became later).
    expect(backlogAfter(600, (k) => (k >= 100 ? 0.006 : 0))).toBeCloseTo(0, 9);
  });

  it('takes frames that come 30 ms late after a stall for backlog', () => {
    expect(backlogAfter(300, (k) => (k >= 290 ? 0.03 : 0))).toBeCloseTo(0.03, 9);
  });

  it('takes a renewed map onto the context clock for no backlog', () => {
    let now = 0;
    const chunker = new TrackFrameChunker(
      PLAN,
      () => now,
      () => undefined,
    );
    for (let k = 0; k < 8; k += 1) {
      // Frames on time; after frame 3 the map moves 50 ms later (the context's clock had run slow and caught up).
      if (k === 4) chunker.clockShifted(0.05);
      now = 0.01 * (k + 1) + (k >= 4 ? 0.05 : 0);
      chunker.push(frame(k));
    }
    expect(chunker.backlogSeconds()).toBeCloseTo(0, 9);
  });
});
