// The track capture's timing figures, shared by the page (its algorithmic latency: trackCapture.ts) and the Worker
// that reads the frames (trackFrameCapture.ts), which the page does not otherwise load.

/** Chromium's AudioData frames of a live track, s: 10 ms each, at any rate. */
export const TRACK_FRAME_SECONDS = 0.01;

/**
 * How long after the frame that completes a chunk is due the Worker wakes, ms: late enough that it has come (one wake
 * per chunk, not one before it and one for it: half the Worker's reading cost), early enough to add little latency.
 */
export const TRACK_WAKE_AFTER_MS = 2;
