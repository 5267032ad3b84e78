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

/** Frame k of a ramp: sample i of the stream is i / 1e6, so a chunk's samples say which input samples it holds. */
function frame(k: number): AudioData {
  return {
    numberOfFrames: FRAME_SAMPLES,
    numberOfChannels: 1,
    sampleRate: RATE_HZ,
    copyTo: (destination: Float32Array) => {
      for (let i = 0; i < FRAME_SAMPLES; i += 1) destination[i] = (k * FRAME_SAMPLES + i) / 1e6;
    },
  } as unknown as AudioData;
}

/** Pushes frames at the given arrival times (context seconds), collecting the chunks. */
function chunksFor(arrivals: number[]): CaptureMessage[] {
  let now = 0;
  const messages: CaptureMessage[] = [];
  const chunker = new TrackFrameChunker(
    PLAN,
    () => now,
    (message) => messages.push(message),
  );
  arrivals.forEach((time, k) => {
    now = time;
    chunker.push(frame(k));
  });
  return messages;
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
});
