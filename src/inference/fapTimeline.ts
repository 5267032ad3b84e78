// Model frames placed on a clock, sampled at any instant by linear interpolation between the two frames around it
// (the paper's interpolation smoothing, step 2 in decode.py), so the face moves the same at any render rate.
import type { FapValues } from '../fap/fapFrame.ts';
import type { ModelFrame } from './fapStream.ts';

export class FapTimeline {
  private frames: ModelFrame[] = [];

  /**
   * @param faps the FAP numbers the frames carry
   * @param framePeriodSeconds 1 / the model's frame rate: a frame covers this long after its time
   * @param keepSeconds frames older than this behind the last sampled instant are dropped
   */
  constructor(
    private readonly faps: readonly number[],
    private readonly framePeriodSeconds: number,
    private readonly keepSeconds = 2,
  ) {}

  get size(): number {
    return this.frames.length;
  }

  /** Time of the newest frame, seconds, or −Infinity when empty. */
  get lastTime(): number {
    return this.frames[this.frames.length - 1]?.time ?? -Infinity;
  }

  /** Adds frames in time order (later frames replace any at or after their time: a new utterance wins). */
  add(frames: readonly ModelFrame[]): void {
    for (const frame of frames) {
      while (this.frames.length > 0 && this.frames[this.frames.length - 1]!.time >= frame.time) this.frames.pop();
      this.frames.push(frame);
    }
  }

  /** Drops every frame at or after `time` (an interrupt). */
  truncateFrom(time: number): void {
    while (this.frames.length > 0 && this.frames[this.frames.length - 1]!.time >= time) this.frames.pop();
  }

  clear(): void {
    this.frames = [];
  }

  /**
   * Writes the FAP values at `time` (seconds) into `target` and returns true when frames cover it: between two
   * consecutive frames it interpolates linearly; within one frame period after the last frame it holds it.
   * Before the first frame, after that, or across a gap of more than two periods it returns false (no speech).
   */
  sample(time: number, target: FapValues): boolean {
    const frames = this.frames;
    this.dropBefore(time - this.keepSeconds);
    if (frames.length === 0 || time < frames[0]!.time) return false;
    // Binary search for the last frame at or before `time`.
    let low = 0;
    let high = frames.length - 1;
    while (low < high) {
      const middle = (low + high + 1) >>> 1;
      if (frames[middle]!.time <= time) low = middle;
      else high = middle - 1;
    }
    const before = frames[low]!;
    const after = frames[low + 1];
    if (!after || after.time - before.time > 2 * this.framePeriodSeconds) {
      if (time - before.time > this.framePeriodSeconds) return false;
      for (const fap of this.faps) target[fap] = before.values[fap]!;
      return true;
    }
    const weight = (time - before.time) / (after.time - before.time);
    for (const fap of this.faps)
      target[fap] = before.values[fap]! + (after.values[fap]! - before.values[fap]!) * weight;
    return true;
  }

  /** Frames with `after < time <= until`, oldest first. */
  framesBetween(after: number, until: number): ModelFrame[] {
    return this.frames.filter((frame) => frame.time > after && frame.time <= until);
  }

  private dropBefore(time: number): void {
    let drop = 0;
    while (drop < this.frames.length - 1 && this.frames[drop + 1]!.time < time) drop += 1;
    if (drop > 0) this.frames.splice(0, drop);
  }
}
