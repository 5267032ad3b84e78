// The sequence model's input (docs/contract.md, "Sequence model"): instead of one context window per output frame,
// the contiguous run of normalised feature frames that a block of consecutive windows covers. Window n starts at
// s_n = c_n − pastFrames; while s_{n+1} = s_n + framesPerOutput the windows of frames n0 … n0 + P − 1 are the slices
// [p·framesPerOutput, p·framesPerOutput + windowFrames) of one run of windowFrames + framesPerOutput·(P − 1) frames,
// the same indices clamped to the frames that exist as the windows' (edge frames repeat). Where the spacing breaks
// (a timing the sequence model does not fit), a new segment starts: the result is the windows' either way.
import { StreamingFeatureFrames, windowFrameCount } from './contextWindows.ts';
import { centreFeatureFrame, type WindowTiming } from './windowTiming.ts';

/** Buffers `StreamingFeatureSequence.release` keeps for reuse at most. */
const MAX_SPARE_SEGMENTS = 4;

/** One run of frames for one sequence-model call: `[windowFrames + framesPerOutput·(outputs − 1), dimension]`. */
export interface FeatureSegment {
  firstOutputFrame: number;
  /** Output frames it gives, ≥ 1. */
  outputs: number;
  /** Feature frames in `frames`. */
  frameCount: number;
  frames: Float32Array;
  /**
   * Its first window starts `framesPerOutput` frames after the last window of the segment before (none between,
   * no reset since): a streaming model's state from that segment carries on into this one.
   */
  continuesPrevious: boolean;
}

/**
 * Streaming: feature frames arrive one at a time; `takeReady` returns the segments of every output frame that is
 * complete, in order. Holds only the frames a later window can still need and the segments not yet taken.
 */
export class StreamingFeatureSequence extends StreamingFeatureFrames {
  private readonly windowFrames: number;
  private segments: FeatureSegment[] = [];
  /** Start frame (unclamped) of the last window added to the open segment, the last of `segments`. */
  private lastWindowStart = 0;
  /** Whether a window was added since the stream began or was reset (`lastWindowStart` is one's). */
  private hasWindow = false;
  /**
   * Segment buffers given back by `release`, for the next segments: a live stream takes one segment per output
   * frame, and a fresh 19 kB buffer each time cost more than copying into it (allocation, page faults, GC).
   */
  private spare: Float32Array[] = [];

  constructor(
    timing: WindowTiming,
    dimension: number,
    private readonly framesPerOutput: number,
  ) {
    super(timing, dimension, framesPerOutput);
    if (!(Number.isInteger(framesPerOutput) && framesPerOutput >= 1))
      throw new RangeError(`framesPerOutput must be a whole number ≥ 1, got ${framesPerOutput}`);
    this.windowFrames = windowFrameCount(timing);
  }

  /**
   * Segments completed since the last call, covering `count` output frames from `firstOutputFrame`. With
   * `untilOutputFrame` (at flush: the batch frame count), first completes every frame below it with edge clamping.
   */
  takeReady(untilOutputFrame?: number): { firstOutputFrame: number; count: number; segments: FeatureSegment[] } {
    if (untilOutputFrame !== undefined && this.frameCount > 0) this.collect(untilOutputFrame);
    const segments = this.segments.map((segment) => ({
      ...segment,
      frames: segment.frames.subarray(0, segment.frameCount * this.dimension),
    }));
    this.segments = [];
    const count = segments.reduce((sum, segment) => sum + segment.outputs, 0);
    return { firstOutputFrame: this.nextOutputFrame - count, count, segments };
  }

  override reset(): void {
    super.reset();
    this.segments = [];
    this.hasWindow = false;
  }

  /**
   * Gives back the buffers of segments taken by `takeReady` once nothing reads them any more (their inference is
   * done): later segments are written into them.
   */
  release(segments: readonly FeatureSegment[]): void {
    for (const { frames } of segments)
      if (this.spare.length < MAX_SPARE_SEGMENTS && frames.byteOffset === 0)
        this.spare.push(new Float32Array(frames.buffer));
  }

  protected collect(end: number): void {
    for (; this.nextOutputFrame < end; this.nextOutputFrame += 1) {
      const start = centreFeatureFrame(this.nextOutputFrame, this.timing) - this.timing.pastFrames;
      const open = this.segments[this.segments.length - 1];
      const follows = this.hasWindow && start === this.lastWindowStart + this.framesPerOutput;
      if (open && follows) {
        this.append(open, start + this.windowFrames - this.framesPerOutput, start + this.windowFrames);
        open.outputs += 1;
      } else {
        const segment: FeatureSegment = {
          firstOutputFrame: this.nextOutputFrame,
          outputs: 1,
          frameCount: 0,
          frames: this.spare.pop() ?? new Float32Array(4 * this.windowFrames * this.dimension),
          continuesPrevious: follows,
        };
        this.append(segment, start, start + this.windowFrames);
        this.segments.push(segment);
      }
      this.lastWindowStart = start;
      this.hasWindow = true;
    }
  }

  /** Appends frames [from, to) (indices clamped to the frames that exist) to `segment`, growing it as needed. */
  private append(segment: FeatureSegment, from: number, to: number): void {
    const needed = (segment.frameCount + to - from) * this.dimension;
    if (needed > segment.frames.length) {
      const grown = new Float32Array(Math.max(needed, 2 * segment.frames.length));
      grown.set(segment.frames.subarray(0, segment.frameCount * this.dimension));
      segment.frames = grown;
    }
    for (let index = from; index < to; index += 1) {
      this.copyFrame(index, segment.frames, segment.frameCount * this.dimension);
      segment.frameCount += 1;
    }
  }
}
