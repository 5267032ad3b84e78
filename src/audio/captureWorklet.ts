// The capture AudioWorklet: mixes its input to mono, resamples it to the model's rate (the library's streaming
// resampler, the same code as offline analysis) and posts chunks to its reader, each of the length the reader's plan
// gives (one per model output frame, ending where that frame becomes complete). Everything is allocated in the
// constructor: each post copies the chunk into the message (structured clone, a few kB), so no buffer comes back and
// `process()` allocates nothing of its own. One message per output frame, not per 10 ms: posting and waking the
// reader cost more than the copy (the analysis Worker's profile, README "Benchmarks").
import { StreamingResampler } from './resample/StreamingResampler.ts';
import {
  CAPTURE_PROCESSOR_NAME,
  type CaptureCommand,
  type CaptureMessage,
  type CaptureProcessorOptions,
} from './captureProtocol.ts';

// The AudioWorkletGlobalScope, which TypeScript's DOM library does not describe.
declare const sampleRate: number;
declare const currentTime: number;
declare class AudioWorkletProcessor {
  readonly port: MessagePort;
}
declare function registerProcessor(
  name: string,
  processor: new (options: { processorOptions: unknown }) => unknown,
): void;

/** The Web Audio render quantum, frames (what a block without input stands for). */
const RENDER_QUANTUM = 128;
/** Largest render quantum we size for up front; a larger one (not in today's browsers) grows the scratch once. */
const MAX_QUANTUM = 1024;

class CaptureProcessor extends AudioWorkletProcessor {
  private readonly resampler: StreamingResampler;
  private readonly plan: readonly number[];
  private readonly repeatFrom: number;
  /** Index into `plan` of the chunk being filled. */
  private planIndex = 0;
  /** Samples the chunk being filled takes: `plan[planIndex]`. */
  private chunkSamples: number;
  /** Preallocated chunk buffers, one per distinct length of the plan (a view of a whole buffer clones only it). */
  private readonly chunks = new Map<number, Float32Array>();
  private mono = new Float32Array(MAX_QUANTUM);
  /** `mono` viewed at the last block length: a view made once per length, not once per block. */
  private monoView = this.mono.subarray(0, RENDER_QUANTUM);
  private resampled: Float32Array;
  private chunk: Float32Array;
  private filled = 0;
  private firstSample = 0;
  private captureStartTime = -1;
  /** Context-rate frames processed since capture started (input and silence blocks alike). */
  private framesSinceStart = 0;

  constructor(options: { processorOptions: unknown }) {
    super();
    const { targetRateHz, chunkSamples, repeatFrom } = options.processorOptions as CaptureProcessorOptions;
    this.resampler = new StreamingResampler(sampleRate, targetRateHz);
    this.plan = chunkSamples;
    this.repeatFrom = repeatFrom;
    for (const length of chunkSamples) if (!this.chunks.has(length)) this.chunks.set(length, new Float32Array(length));
    this.chunkSamples = chunkSamples[0]!;
    this.chunk = this.chunks.get(this.chunkSamples)!;
    this.resampled = new Float32Array(this.resampler.maxOutputLength(MAX_QUANTUM) + this.resampler.maxFlushLength());
    this.port.onmessage = (event: MessageEvent<CaptureCommand>) => {
      if (event.data.kind === 'flush') this.flush();
    };
  }

  process(inputs: Float32Array[][]): boolean {
    const channels = inputs[0];
    if (!channels || channels.length === 0) {
      // No input this block (a paused media element, a stream that went quiet): once capture has started, count it
      // as silence, so that sample n of the stream stays at captureStartTime + n / rate on the context clock.
      if (this.captureStartTime >= 0) {
        this.anchorStart(RENDER_QUANTUM);
        const silence = this.viewOfLength(RENDER_QUANTUM);
        silence.fill(0);
        this.append(this.resampler.process(silence, this.resampled));
      }
      return true;
    }
    const length = channels[0]!.length;
    if (this.captureStartTime < 0) this.captureStartTime = currentTime;
    this.anchorStart(length);
    if (length > this.mono.length) {
      this.mono = new Float32Array(length);
      this.monoView = this.mono;
      this.resampled = new Float32Array(this.resampler.maxOutputLength(length) + this.resampler.maxFlushLength());
    }
    const mono = this.viewOfLength(length);
    mono.set(channels[0]!);
    for (let c = 1; c < channels.length; c += 1) {
      const channel = channels[c]!;
      for (let i = 0; i < length; i += 1) mono[i]! += channel[i]!;
    }
    const scale = 1 / channels.length;
    for (let i = 0; i < length; i += 1) {
      // Clipped to full scale; NaN (a broken node upstream) becomes silence: a live stream cannot be refused
      // sample by sample, and one NaN would spread through the resampler into every feature after it.
      const value = mono[i]! * scale;
      mono[i] = value >= -1 ? (value <= 1 ? value : 1) : value < -1 ? -1 : 0;
    }
    this.append(this.resampler.process(mono, this.resampled));
    return true;
  }

  /**
   * Before the first chunk is posted, moves `captureStartTime` later where `currentTime` has run ahead of the frames
   * processed since it (Chromium's first blocks can see a stale `currentTime`, tens to hundreds of ms early: every
   * frame would then be stamped that much early and shown that much late). Then counts this block's `length` frames.
   */
  private anchorStart(length: number): void {
    if (this.firstSample === 0 && this.filled < this.chunkSamples)
      this.captureStartTime = Math.max(this.captureStartTime, currentTime - this.framesSinceStart / sampleRate);
    this.framesSinceStart += length;
  }

  /** Moves `count` resampled samples into chunks, posting each full one. */
  private append(count: number): void {
    let offset = 0;
    while (offset < count) {
      const copied = Math.min(count - offset, this.chunkSamples - this.filled);
      const chunk = this.chunk;
      const resampled = this.resampled;
      for (let i = 0; i < copied; i += 1) chunk[this.filled + i] = resampled[offset + i]!;
      this.filled += copied;
      offset += copied;
      if (this.filled === this.chunkSamples) this.post();
    }
  }

  private post(): void {
    const message: CaptureMessage = {
      kind: 'audio',
      samples: this.chunk,
      firstSample: this.firstSample,
      captureStartTime: this.captureStartTime,
      postedAtTime: currentTime,
    };
    this.port.postMessage(message); // copied: `chunk` is ours again at once
    this.firstSample += this.chunkSamples;
    this.nextChunk(this.planIndex + 1 < this.plan.length ? this.planIndex + 1 : this.repeatFrom);
  }

  /** Starts filling chunk `planIndex` of the plan. */
  private nextChunk(planIndex: number): void {
    this.planIndex = planIndex;
    this.chunkSamples = this.plan[planIndex]!;
    this.chunk = this.chunks.get(this.chunkSamples)!;
    this.filled = 0;
  }

  private flush(): void {
    const tail = this.resampler.flush(this.resampled);
    const samples = new Float32Array(this.filled + tail); // once per flush, not per block
    samples.set(this.chunk.subarray(0, this.filled));
    samples.set(this.resampled.subarray(0, tail), this.filled);
    const message: CaptureMessage = {
      kind: 'flushed',
      samples,
      firstSample: this.firstSample,
      captureStartTime: this.captureStartTime,
    };
    this.port.postMessage(message, [samples.buffer]);
    this.resampler.reset();
    this.nextChunk(0);
    this.firstSample = 0;
    this.captureStartTime = -1;
    this.framesSinceStart = 0;
  }

  private viewOfLength(length: number): Float32Array {
    if (this.monoView.length !== length) this.monoView = this.mono.subarray(0, length);
    return this.monoView;
  }
}

registerProcessor(CAPTURE_PROCESSOR_NAME, CaptureProcessor);
