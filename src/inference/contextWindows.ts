// Context windows: the model input for output frame n is the normalised feature frames c_n − past … c_n + future,
// indices clamped to the frames that exist (edge frames repeat). Batch and streaming give identical windows.
import { centreFeatureFrame, readyOutputFrameCount, windowFrameCount, type WindowTiming } from './windowTiming.ts';

export { windowFrameCount };

/**
 * Writes the window of output frame `outputFrame` into `target` at `targetOffset`: `[windowFrames, dimension]`.
 * `frame(i, out, offset)` copies feature frame `i` (already clamped to `[0, frameCount − 1]`).
 */
function writeWindow(
  outputFrame: number,
  frameCount: number,
  timing: WindowTiming,
  dimension: number,
  copyFrame: (index: number, target: Float32Array, offset: number) => void,
  target: Float32Array,
  targetOffset: number,
): void {
  const centre = centreFeatureFrame(outputFrame, timing);
  const frames = windowFrameCount(timing);
  for (let k = 0; k < frames; k += 1) {
    const index = Math.min(Math.max(centre - timing.pastFrames + k, 0), frameCount - 1);
    copyFrame(index, target, targetOffset + k * dimension);
  }
}

/**
 * All windows of a whole signal: `features` is `[frameCount, dimension]` row-major (normalised); returns
 * `[outputFrames, windowFrames, dimension]` row-major.
 */
export function assembleContextWindows(
  features: Float32Array,
  dimension: number,
  outputFrames: number,
  timing: WindowTiming,
): Float32Array {
  const frameCount = features.length / dimension;
  if (!Number.isInteger(frameCount))
    throw new RangeError(`features length ${features.length} is not a multiple of ${dimension}`);
  const windowSize = windowFrameCount(timing) * dimension;
  const windows = new Float32Array(outputFrames * windowSize);
  if (frameCount === 0) return windows;
  const copyFrame = (index: number, target: Float32Array, offset: number): void => {
    target.set(features.subarray(index * dimension, (index + 1) * dimension), offset);
  };
  for (let n = 0; n < outputFrames; n += 1)
    writeWindow(n, frameCount, timing, dimension, copyFrame, windows, n * windowSize);
  return windows;
}

/**
 * The streaming base: feature frames arrive one at a time and are held in a ring buffer sized at creation (only the
 * frames a later window can still need); each push hands the output frames it completes to `collect`.
 */
export abstract class StreamingFeatureFrames {
  private readonly ring: Float32Array; // [capacity, dimension]
  private readonly capacity: number;
  protected frameCount = 0;
  protected nextOutputFrame = 0;

  /** `extraFrames`: frames to hold beyond a window and one output frame's hop (a step between windows). */
  constructor(
    protected readonly timing: WindowTiming,
    protected readonly dimension: number,
    extraFrames = 0,
  ) {
    const featureFramesPerOutputFrame = timing.sampleRateHz / timing.hopSamples / timing.outputFrameRateHz;
    this.capacity = windowFrameCount(timing) + Math.max(extraFrames, Math.ceil(featureFramesPerOutputFrame)) + 4;
    this.ring = new Float32Array(this.capacity * dimension);
  }

  /** Output frames whose input is complete so far (taken or not). */
  get emittedOutputFrames(): number {
    return this.nextOutputFrame;
  }

  /** Feature frames received so far. */
  get receivedFeatureFrames(): number {
    return this.frameCount;
  }

  /** Appends one normalised feature frame, `[dimension]`, and collects the output frames it completes. */
  push(frame: Float32Array): void {
    if (frame.length !== this.dimension)
      throw new RangeError(`a feature frame has ${frame.length} values, not ${this.dimension}`);
    this.ring.set(frame, (this.frameCount % this.capacity) * this.dimension);
    this.frameCount += 1;
    this.collect(readyOutputFrameCount(this.frameCount, this.timing));
  }

  reset(): void {
    this.frameCount = 0;
    this.nextOutputFrame = 0;
  }

  /** Copies feature frame `index`, clamped to `[0, frameCount − 1]`, into `target` at `offset`. */
  protected copyFrame(index: number, target: Float32Array, offset: number): void {
    const clamped = Math.min(Math.max(index, 0), this.frameCount - 1);
    if (clamped < this.frameCount - this.capacity)
      throw new RangeError(`feature frame ${clamped} left the ring buffer (capacity too small)`);
    const start = (clamped % this.capacity) * this.dimension;
    // A loop, not set(subarray()): no view allocated per frame (a live stream copies 30 per output frame).
    const ring = this.ring;
    for (let i = 0; i < this.dimension; i += 1) target[offset + i] = ring[start + i]!;
  }

  /** Takes in every output frame below `end` not taken in yet (`nextOutputFrame` onwards). */
  protected abstract collect(end: number): void;
}

/**
 * The streaming side: feature frames arrive one at a time; `takeReady` returns the windows of every output frame
 * that is complete. Each window is copied out as soon as it is complete, so any number of pushes may come between
 * two `takeReady`s.
 */
export class StreamingContextWindows extends StreamingFeatureFrames {
  private readonly windowSize: number;
  private firstPendingOutputFrame = 0;
  private pending: Float32Array[] = []; // complete windows not yet taken, each [windowFrames, dimension]

  constructor(timing: WindowTiming, dimension: number) {
    super(timing, dimension);
    this.windowSize = windowFrameCount(timing) * dimension;
  }

  /**
   * Windows completed since the last call, `[count, windowFrames, dimension]`, starting at `firstOutputFrame`.
   * With `untilOutputFrame` (at flush: the batch frame count), first completes every frame below it with edge
   * clamping.
   */
  takeReady(untilOutputFrame?: number): { firstOutputFrame: number; count: number; windows: Float32Array } {
    if (untilOutputFrame !== undefined && this.frameCount > 0) this.collect(untilOutputFrame);
    const firstOutputFrame = this.firstPendingOutputFrame;
    const count = this.pending.length;
    const windows = new Float32Array(count * this.windowSize);
    this.pending.forEach((window, k) => windows.set(window, k * this.windowSize));
    this.pending = [];
    this.firstPendingOutputFrame = this.nextOutputFrame;
    return { firstOutputFrame, count, windows };
  }

  override reset(): void {
    super.reset();
    this.firstPendingOutputFrame = 0;
    this.pending = [];
  }

  protected collect(end: number): void {
    const copyFrame = this.copyFrame.bind(this);
    for (; this.nextOutputFrame < end; this.nextOutputFrame += 1) {
      const window = new Float32Array(this.windowSize);
      writeWindow(this.nextOutputFrame, this.frameCount, this.timing, this.dimension, copyFrame, window, 0);
      this.pending.push(window);
    }
  }
}
