// The paper's interpolation smoothing, as training/speechface_training/decode.py reads it:
// 1. at the model rate, a centred moving average over `movingAverageFrames` decoded frames (edges repeat);
// 2. at render time, linear interpolation between consecutive smoothed frames (see FapTimeline).
import { createFapValues, type FapValues } from '../fap/fapFrame.ts';
import { parseSmoothing, type MovingAverage } from './smoothingConfig.ts';

export { parseSmoothing, type MovingAverage };

/** Model frames after frame n that smoothed frame n needs. */
export function smoothingLookaheadFrames(smoothing: MovingAverage): number {
  return (smoothing.frames - 1) / 2;
}

/** Batch smoothing of whole tracks: `[frames]` of FapValues → the same count, averaged over `faps` only. */
export function smoothFrames(
  frames: readonly FapValues[],
  faps: readonly number[],
  smoothing: MovingAverage,
): FapValues[] {
  const half = smoothingLookaheadFrames(smoothing);
  const last = frames.length - 1;
  return frames.map((_, n) => {
    const values = createFapValues();
    for (let offset = -half; offset <= half; offset += 1) {
      const source = frames[Math.min(Math.max(n + offset, 0), last)]!;
      for (const fap of faps) values[fap]! += source[fap]! / smoothing.frames;
    }
    return values;
  });
}

/**
 * Streaming smoothing: decoded frames go in one by one; smoothed frame n comes out once frame n + half is in, and
 * `flush` emits the rest with the end clamped, so the concatenation equals `smoothFrames` on the whole track.
 */
export class StreamingSmoother {
  private readonly history: FapValues[] = [];
  private received = 0;
  private emitted = 0;

  constructor(
    private readonly faps: readonly number[],
    private readonly smoothing: MovingAverage,
  ) {}

  push(frame: FapValues): FapValues[] {
    this.history.push(frame);
    this.received += 1;
    const half = smoothingLookaheadFrames(this.smoothing);
    const out: FapValues[] = [];
    while (this.emitted + half <= this.received - 1) out.push(this.emit(this.received - 1));
    this.trim();
    return out;
  }

  flush(): FapValues[] {
    const out: FapValues[] = [];
    while (this.emitted < this.received) out.push(this.emit(this.received - 1));
    this.trim();
    return out;
  }

  reset(): void {
    this.history.length = 0;
    this.received = 0;
    this.emitted = 0;
  }

  private emit(lastIndex: number): FapValues {
    const half = smoothingLookaheadFrames(this.smoothing);
    const firstHeld = this.received - this.history.length;
    const n = this.emitted;
    const values = createFapValues();
    for (let offset = -half; offset <= half; offset += 1) {
      const index = Math.min(Math.max(n + offset, 0), lastIndex);
      const source = this.history[index - firstHeld]!;
      for (const fap of this.faps) values[fap]! += source[fap]! / this.smoothing.frames;
    }
    this.emitted += 1;
    return values;
  }

  /** Keeps only the frames a later output can read: from emitted − half on. */
  private trim(): void {
    const half = smoothingLookaheadFrames(this.smoothing);
    const firstNeeded = Math.max(0, this.emitted - half);
    const firstHeld = this.received - this.history.length;
    if (firstNeeded > firstHeld) this.history.splice(0, Math.min(firstNeeded - firstHeld, this.history.length - 1));
  }
}
