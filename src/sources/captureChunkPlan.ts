// How the capture worklet cuts the live signal into messages: one chunk per model output frame, each ending at the
// sample that completes that frame, so that a frame is analysed as soon as its last sample is captured and no
// message carries samples that complete nothing (a 10 ms chunk per message cost the analysis Worker and the audio
// thread four times the messages for the same frames).
import type { CaptureProcessorOptions } from '../audio/captureProtocol.ts';
import { centreFeatureFrame, type WindowTiming } from '../inference/windowTiming.ts';

/** Longest repeating cycle of chunk lengths looked for, output frames (a rational frame period repeats sooner). */
const MAX_CYCLE_FRAMES = 64;

/**
 * Target-rate samples a stream needs before output frame `n` is complete: its window's last feature frame
 * (centre + futureFrames, at least frame 0) must exist, and feature frame k ends at sample k·hop + window.
 */
export function completingSampleCount(n: number, timing: WindowTiming): number {
  const lastFrame = Math.max(0, centreFeatureFrame(n, timing) + timing.futureFrames);
  return lastFrame * timing.hopSamples + timing.windowSamples;
}

/**
 * The worklet's chunk plan: chunk k ends where the k-th distinct completing sample count falls (frames that complete
 * together share a chunk); the lengths settle into a cycle (one frame period, in whole hops), which the plan repeats.
 * Where no cycle of up to MAX_CYCLE_FRAMES frames is found (a frame rate and hop with no small common period), one
 * hop per chunk: frames then wait for at most one hop's samples.
 */
export function captureChunkPlan(timing: WindowTiming): Pick<CaptureProcessorOptions, 'chunkSamples' | 'repeatFrom'> {
  const ends: number[] = [];
  const horizon = 4 * MAX_CYCLE_FRAMES + 8;
  for (let n = 0; ends.length < horizon; n += 1) {
    const end = completingSampleCount(n, timing);
    if (end > (ends[ends.length - 1] ?? 0)) ends.push(end);
  }
  const lengths = ends.map((end, k) => end - (ends[k - 1] ?? 0));
  // The start (frames whose window is clamped at sample 0) is irregular; from MAX_CYCLE_FRAMES on it is periodic.
  const settled = MAX_CYCLE_FRAMES;
  for (let cycle = 1; cycle <= MAX_CYCLE_FRAMES; cycle += 1) {
    let repeats = true;
    for (let k = settled; k + cycle < lengths.length && repeats; k += 1) repeats = lengths[k] === lengths[k + cycle];
    if (!repeats) continue;
    // The earliest index from which the sequence is that cycle repeated.
    let from = settled;
    while (from > 0 && lengths[from - 1] === lengths[from - 1 + cycle]) from -= 1;
    return { chunkSamples: lengths.slice(0, from + cycle), repeatFrom: from };
  }
  return { chunkSamples: [timing.hopSamples], repeatFrom: 0 };
}

/** Samples of chunk `k` (0-based) under `plan`: its entries in turn, then those from `repeatFrom` on, repeating. */
export function planChunkSamples(
  plan: Pick<CaptureProcessorOptions, 'chunkSamples' | 'repeatFrom'>,
  k: number,
): number {
  const { chunkSamples, repeatFrom } = plan;
  const index = k < chunkSamples.length ? k : repeatFrom + ((k - repeatFrom) % (chunkSamples.length - repeatFrom));
  return chunkSamples[index]!;
}
