// The track capture's timing figure shared by the page (its algorithmic latency: trackCapture.ts) and the Worker
// that reads the frames (trackFrameCapture.ts), which the page does not otherwise load.

/**
 * How long after the frame that completes a chunk is due the Worker wakes, ms: late enough that it has come (one wake
 * per chunk, not one before it and one for it: half the Worker's reading cost), early enough to add little latency.
 */
export const TRACK_WAKE_AFTER_MS = 2;
