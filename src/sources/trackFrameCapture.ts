// The live capture without an AudioWorklet, where the browser has MediaStreamTrackProcessor (Chromium): the track's
// AudioData frames (10 ms each in Chromium) are read in the analysis Worker, mixed to mono, clipped, resampled to the
// model's rate (the streaming resampler the worklet runs) and cut by the same chunk plan, one CaptureMessage per
// output frame, stamped on the AudioContext's clock. The worklet's audio thread costs a render quantum's wake-up
// every 2.7 ms whether or not a chunk is due; here the Worker sleeps until just after the frame that completes the
// next chunk is due, and then takes the frames queued meanwhile at once (README "Benchmarks").
import type { CaptureMessage, CaptureProcessorOptions } from '../audio/captureProtocol.ts';
import { StreamingResampler } from '../audio/resample/StreamingResampler.ts';
import { checkResamplerRate } from '../audio/resample/resamplerDesign.ts';
import { SpeechFaceError } from '../errors.ts';
import { planChunkSamples } from './captureChunkPlan.ts';
import { TRACK_WAKE_AFTER_MS } from './trackFrameTiming.ts';

/** What the main thread posts first on a live job's port to have the Worker read a track instead of a worklet. */
export interface TrackFramesStart extends CaptureProcessorOptions {
  readonly kind: 'track-frames';
  /** A MediaStreamTrackProcessor's `readable` (transferred). */
  readonly readable: ReadableStream<AudioData>;
  /**
   * The AudioContext's clock at one instant: `contextTime` (s, its currentTime) when `performance.timeOrigin +
   * performance.now()` was `epochMs` (ms) on the main thread; the Worker's own `timeOrigin + now()` maps onto it.
   */
  readonly clock: { readonly contextTime: number; readonly epochMs: number };
}

/** How far before its stamp a frame may arrive before its first samples are dropped, s (the clocks' jitter). */
const EARLY_TOLERANCE_SECONDS = 0.001;

/**
 * The longest gap between frames' timestamps that is filled with silence, s: frames the processor dropped (its 1 s
 * buffer overflowed while the Worker stalled), a track muted for a moment. A longer one (a track muted for long, a
 * timestamp that jumped) is not filled: the timestamps are followed again from that frame on.
 */
const MAX_GAP_FILL_SECONDS = 10;

/**
 * Input seconds per window of the least frame delay (TrackFrameChunker.backlogSeconds): longer than the backlog the
 * processor can hold (MAX_BUFFERED_FRAMES in trackCapture.ts, 1 s) and its catching up, so that a backlog is never
 * taken for the frames' usual delay.
 */
const LEAST_DELAY_WINDOW_SECONDS = 2;

/**
 * The AudioContext time at the Worker's `performance.now()` 0, mapped through `clock`, s: the context time now is
 * this + performance.now() / 1000 (computed once per map: reading performance.timeOrigin costs as much as now()).
 */
function contextTimeAtZero(clock: TrackFramesStart['clock']): number {
  return clock.contextTime + (performance.timeOrigin - clock.epochMs) / 1000;
}

/**
 * Cuts AudioData frames into CaptureMessages (the same messages the capture worklet posts), each to `onMessage`
 * synchronously; a message's `samples` is the chunker's buffer, valid until `onMessage` returns (the next chunk is
 * written into it): a reader that keeps it copies it. Throws
 * UNSUPPORTED_SAMPLE_RATE at a frame whose rate the resampler cannot take, UNSUPPORTED_INPUT where the rate changes.
 */
export class TrackFrameChunker {
  private resampler: StreamingResampler | undefined;
  private inputRateHz = 0;
  private plane = new Float32Array(0);
  private mono = new Float32Array(0);
  private resampled = new Float32Array(0);
  private chunk: Float32Array;
  private chunkIndex = 0;
  private filled = 0;
  private firstSample = 0;
  private captureStartTime = Number.POSITIVE_INFINITY;
  /** Input-rate frames taken since capture started. */
  private inputFrames = 0;
  /**
   * The least delay between a frame's last sample (its stamp) and its arrival over the last LEAST_DELAY_WINDOW_SECONDS
   * to twice that of input, s: how late frames come when the reading keeps up (delivery, the stamp's anchoring);
   * what a frame comes later than that is backlog. Two windows, the one filling and the one before: a least over
   * the whole capture kept one early frame's delay for ever (a delivery that became later, a map onto the context's
   * clock renewed once with a low error), and the reading then woke before every chunk's last frame had come,
   * twice per chunk.
   */
  private leastDelayFilling = Number.POSITIVE_INFINITY;
  private leastDelayBefore = Number.POSITIVE_INFINITY;
  /** Input-rate frames taken into the window filling. */
  private leastDelayFrames = 0;
  private latestDelaySeconds = 0;
  /**
   * The timestamp (µs) the next frame should have: the first frame's (or the last one followed from: gapSamples)
   * plus the input samples taken since, zeros filled in included; undefined until a frame with a timestamp comes.
   */
  private nextTimestampUs: number | undefined;

  constructor(
    private readonly options: CaptureProcessorOptions,
    private readonly now: () => number,
    private readonly onMessage: (message: CaptureMessage) => void,
  ) {
    this.chunk = new Float32Array(planChunkSamples(options, 0));
  }

  /** Takes one frame (the caller closes it). */
  push(frame: AudioData): void {
    const length = frame.numberOfFrames;
    const resampler = this.resamplerFor(frame.sampleRate, length);
    if (this.plane.length < length) {
      this.plane = new Float32Array(length);
      this.mono = new Float32Array(length);
    }
    // Frames that never came (dropped by the processor) are silence of their length, so that the samples after
    // them stay on the clock (the worklet counts a quantum without input as silence in the same way).
    const gap = this.gapSamples(frame.timestamp, length);
    if (gap > 0) this.fillSilence(resampler, gap, length);
    const mono = this.mono.subarray(0, length);
    const channels = frame.numberOfChannels;
    for (let c = 0; c < channels; c += 1) {
      const plane = c === 0 ? mono : this.plane.subarray(0, length);
      frame.copyTo(plane, { planeIndex: c, format: 'f32-planar' });
      if (c > 0) for (let i = 0; i < length; i += 1) mono[i]! += plane[i]!;
    }
    const scale = 1 / channels;
    for (let i = 0; i < length; i += 1) {
      // As in the worklet: clipped to full scale, NaN as silence.
      const value = mono[i]! * scale;
      mono[i] = value >= -1 ? (value <= 1 ? value : 1) : value < -1 ? -1 : 0;
    }
    // No sample is stamped after it arrived (a frame's last sample was captured no later than now). Until the first
    // chunk is out, sample 0's stamp moves earlier to keep it so (frames the processor had queued before the first
    // read come at once, and stamping from them alone would put every later frame that much late); after it, the
    // stamps are fixed, so a frame that comes before its stamp (the first frames were all late, or the device's
    // clock runs faster than the context's) has its first samples dropped, as many as it is early.
    const now = this.now();
    let skipped = 0;
    if (this.firstSample === 0)
      this.captureStartTime = Math.min(this.captureStartTime, now - (this.inputFrames + length) / this.inputRateHz);
    else {
      const earlySeconds = this.captureStartTime + (this.inputFrames + length) / this.inputRateHz - now;
      if (earlySeconds > EARLY_TOLERANCE_SECONDS)
        skipped = Math.min(length, Math.round(earlySeconds * this.inputRateHz));
    }
    this.inputFrames += length - skipped;
    this.latestDelaySeconds = now - (this.captureStartTime + this.inputFrames / this.inputRateHz);
    this.leastDelayFilling = Math.min(this.leastDelayFilling, this.latestDelaySeconds);
    this.leastDelayFrames += length;
    if (this.leastDelayFrames >= LEAST_DELAY_WINDOW_SECONDS * this.inputRateHz) {
      this.leastDelayBefore = this.leastDelayFilling;
      this.leastDelayFilling = Number.POSITIVE_INFINITY;
      this.leastDelayFrames = 0;
    }
    this.append(resampler.process(skipped > 0 ? mono.subarray(skipped) : mono, this.resampled));
  }

  /**
   * Forgets the frames' timestamps (frames were dropped on purpose, while the context's clock stood still): the next
   * frame's timestamp is followed from, whatever its gap.
   */
  forgetTimestamps(): void {
    this.nextTimestampUs = undefined;
  }

  /** Seconds of input still to come before the chunk being filled is complete. */
  secondsUntilChunk(): number {
    return (this.chunk.length - this.filled) / this.options.targetRateHz;
  }

  /**
   * The Worker's map onto the context's clock moved by `shiftSeconds` (s, + = later; a renewed map): the delays seen
   * move with it, so the move is not taken for a backlog.
   */
  clockShifted(shiftSeconds: number): void {
    this.leastDelayFilling += shiftSeconds;
    this.leastDelayBefore += shiftSeconds;
    this.latestDelaySeconds += shiftSeconds;
  }

  /** How far the reading is behind the capture at the last frame taken, s: its delay beyond the least seen. */
  backlogSeconds(): number {
    return this.latestDelaySeconds - Math.min(this.leastDelayFilling, this.leastDelayBefore);
  }

  private resamplerFor(rateHz: number, length: number): StreamingResampler {
    if (!this.resampler || rateHz !== this.inputRateHz) {
      if (this.resampler)
        throw new SpeechFaceError(
          'UNSUPPORTED_INPUT',
          `the audio track's sample rate changed from ${this.inputRateHz} to ${rateHz} Hz during capture ` +
            '(another device); connect the source again',
        );
      checkResamplerRate("the audio track's sample rate", rateHz);
      this.resampler = new StreamingResampler(rateHz, this.options.targetRateHz);
      this.inputRateHz = rateHz;
    }
    const needed = this.resampler.maxOutputLength(length);
    if (this.resampled.length < needed) this.resampled = new Float32Array(needed);
    return this.resampler;
  }

  /**
   * Input-rate samples missing before a frame of `length` samples stamped `timestampUs` (µs): none where it comes
   * within half a frame of its expected timestamp (the timestamps' jitter); where it is earlier than that, or later
   * by more than MAX_GAP_FILL_SECONDS, none either, and the timestamps are followed from it on.
   */
  private gapSamples(timestampUs: number, length: number): number {
    if (!Number.isFinite(timestampUs)) return 0;
    const expectedUs = this.nextTimestampUs ?? timestampUs;
    const gapSeconds = (timestampUs - expectedUs) / 1e6;
    const halfFrameSeconds = length / this.inputRateHz / 2;
    let gap = 0;
    if (gapSeconds > halfFrameSeconds && gapSeconds <= MAX_GAP_FILL_SECONDS)
      gap = Math.round(gapSeconds * this.inputRateHz);
    const followed = Math.abs(gapSeconds) <= halfFrameSeconds || gap > 0 ? expectedUs : timestampUs;
    this.nextTimestampUs = followed + ((gap + length) / this.inputRateHz) * 1e6;
    return gap;
  }

  /** Appends `count` input-rate zeros, through the resampler, `blockLength` (what its buffers take) at a time. */
  private fillSilence(resampler: StreamingResampler, count: number, blockLength: number): void {
    const silence = this.mono.subarray(0, blockLength).fill(0);
    for (let done = 0; done < count; done += blockLength) {
      const block = Math.min(blockLength, count - done);
      this.inputFrames += block;
      this.append(resampler.process(silence.subarray(0, block), this.resampled));
    }
  }

  private append(count: number): void {
    let offset = 0;
    while (offset < count) {
      const copied = Math.min(count - offset, this.chunk.length - this.filled);
      this.chunk.set(this.resampled.subarray(offset, offset + copied), this.filled);
      this.filled += copied;
      offset += copied;
      if (this.filled === this.chunk.length) this.post();
    }
  }

  private post(): void {
    const samples = this.chunk;
    this.onMessage({
      kind: 'audio',
      samples,
      firstSample: this.firstSample,
      captureStartTime: this.captureStartTime,
      postedAtTime: this.now(),
    });
    this.firstSample += samples.length;
    this.chunkIndex += 1;
    // The same buffer again while the plan's length stays (every chunk after the first few): `onMessage` has read it.
    const next = planChunkSamples(this.options, this.chunkIndex);
    if (next !== samples.length) this.chunk = new Float32Array(next);
    this.filled = 0;
  }
}

/**
 * What the main thread posts on the port after the start: the AudioContext started or stopped running, or, each
 * second while it runs, its clock again (trackCapture.ts).
 */
export interface TrackClockChange {
  readonly kind: 'track-clock';
  /** Whether the context's clock runs; while it does not, frames are dropped (as the worklet gets no input). */
  readonly running: boolean;
  readonly clock: TrackFramesStart['clock'];
}

/** A track being read: `clockChanged` takes a TrackClockChange, `stop` ends the reading. */
export interface TrackReading {
  clockChanged(change: TrackClockChange): void;
  stop(): void;
}

/**
 * Reads `start.readable` until it ends or is stopped, each chunk to `onMessage` (synchronously, in order; its
 * samples valid until `onMessage` returns, as TrackFrameChunker's); a failure
 * (a rate the resampler cannot take, a broken stream) goes to `onError` and stops the reading.
 */
export function readTrackFrames(
  start: TrackFramesStart,
  onMessage: (message: CaptureMessage) => void,
  onError: (error: unknown) => void,
): TrackReading {
  const reader = start.readable.getReader();
  let atZero = contextTimeAtZero(start.clock);
  let running = true;
  const chunker = new TrackFrameChunker(start, () => atZero + performance.now() / 1000, onMessage);
  let stopped = false;
  let wake: ReturnType<typeof setTimeout> | undefined;
  const sleep = (ms: number): Promise<void> => new Promise((resolve) => (wake = setTimeout(resolve, ms)));
  const loop = async (): Promise<void> => {
    while (!stopped) {
      const { value: frame, done } = await reader.read();
      if (done) return;
      const frameSeconds = frame.numberOfFrames / frame.sampleRate;
      try {
        if (!stopped && running) chunker.push(frame);
        else chunker.forgetTimestamps();
      } finally {
        frame.close();
      }
      // Frames queue in the processor meanwhile (maxBufferSize); the reads after the sleep take them at once, the
      // completing one included when it came on time. Behind the capture (a stalled Worker, a late timer), the sleep
      // is shorter or none, so that the reading catches up.
      const framesToCome = Math.ceil(chunker.secondsUntilChunk() / frameSeconds - 1e-9);
      const aheadSeconds = framesToCome * frameSeconds - chunker.backlogSeconds();
      const sleepMs = aheadSeconds * 1000 + TRACK_WAKE_AFTER_MS;
      if (sleepMs >= 1 && running && !stopped) await sleep(sleepMs);
    }
  };
  const stop = (): void => {
    if (stopped) return;
    stopped = true;
    clearTimeout(wake);
    reader.cancel().catch(() => undefined);
  };
  loop().catch((error: unknown) => {
    if (stopped) return;
    stop();
    onError(error);
  });
  return {
    clockChanged: (change) => {
      running = change.running;
      const renewed = contextTimeAtZero(change.clock);
      chunker.clockShifted(renewed - atZero);
      atZero = renewed;
    },
    stop,
  };
}

/**
 * The Worker's side of a live job's `port`: the capture worklet's CaptureMessages, each to `onMessage`; or, where the
 * first message is a TrackFramesStart, the chunks of its track. Returns what stops listening (and reading).
 */
export function listenToCapture(
  port: MessagePort,
  onError: (error: unknown) => void,
  onMessage: (message: CaptureMessage) => void,
): () => void {
  let reading: TrackReading | undefined;
  port.onmessage = (event: MessageEvent<CaptureMessage | TrackFramesStart | TrackClockChange>) => {
    const message = event.data;
    if (message.kind === 'track-frames') reading ??= readTrackFrames(message, onMessage, onError);
    else if (message.kind === 'track-clock') reading?.clockChanged(message);
    else onMessage(message);
  };
  return () => {
    port.onmessage = null;
    port.close();
    reading?.stop();
  };
}
