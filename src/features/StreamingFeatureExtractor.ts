import { checkSamples } from './checkSamples.ts';
import type { FeatureFrames } from './computeFeatures.ts';
import type { FeatureConfig } from './featureConfig.ts';
import { FrameAnalyzer } from './frameAnalyzer.ts';
import { createRastaState, type RastaState } from './rastaPlp.ts';

/** Samples copied into the history buffer per step, whatever the caller's chunk size. */
const BLOCK_SAMPLES = 4096;

/**
 * Features of a stream, frame by frame as soon as each frame's last sample arrives: any chunking of a signal
 * gives exactly the frames `computeFeatures` gives for the whole of it (the features read no audio past their
 * frame's end). Holds the sample history (the F0 tracker reads ceil(fs/minHz) + 1 samples before each frame)
 * and the RASTA filter state; the buffers are allocated once, only each `push` result is new.
 */
export class StreamingFeatureExtractor {
  readonly config: FeatureConfig;
  readonly dimension: number;
  private readonly analyzer: FrameAnalyzer;
  private readonly rasta: RastaState;
  /** Samples [bufferStart, bufferStart + bufferLength) of the stream, float64 (as the batch path reads them). */
  private readonly buffer: Float64Array;
  private readonly historyFrame: Float64Array;
  private bufferStart = 0;
  private bufferLength = 0;
  private samplesReceived = 0;
  private nextFrame = 0;

  constructor(config: FeatureConfig) {
    this.config = config;
    this.analyzer = new FrameAnalyzer(config);
    this.dimension = this.analyzer.dimension;
    this.rasta = createRastaState(config.rastaPlp?.bandCount ?? 0);
    const span = this.analyzer.historySamples + config.windowLengthSamples;
    this.buffer = new Float64Array(span + Math.max(BLOCK_SAMPLES, config.hopLengthSamples));
    this.historyFrame = new Float64Array(span);
    this.reset();
  }

  /** Frames emitted so far (the index of the next one). */
  get frameIndex(): number {
    return this.nextFrame;
  }

  /** Start a new signal: sample history, frame count and RASTA state forgotten. */
  reset(): void {
    const history = this.analyzer.historySamples;
    // Zeros stand for the samples before the signal start.
    this.buffer.fill(0);
    this.bufferStart = -history;
    this.bufferLength = history;
    this.samplesReceived = 0;
    this.nextFrame = 0;
    this.rasta.started = false;
  }

  /**
   * Append `chunk` (any length, mono at `config.sampleRateHz`) and return the frames it completes,
   * [frames, dimension] row-major. Throws `SpeechFaceError` on NaN/∞ samples (nothing is consumed).
   */
  push(chunk: Float32Array): FeatureFrames {
    checkSamples(chunk, { firstIndex: this.samplesReceived });
    const { hopLengthSamples: hop, windowLengthSamples: windowLength } = this.config;
    const completeFrames = Math.max(0, Math.floor((this.samplesReceived + chunk.length - windowLength) / hop) + 1);
    const frames = Math.max(0, completeFrames - this.nextFrame);
    const data = new Float32Array(frames * this.dimension);
    let written = 0;
    let consumed = 0;
    while (consumed < chunk.length) {
      const copied = Math.min(chunk.length - consumed, this.buffer.length - this.bufferLength);
      for (let i = 0; i < copied; i++) this.buffer[this.bufferLength + i] = chunk[consumed + i] ?? 0;
      this.bufferLength += copied;
      consumed += copied;
      this.samplesReceived += copied;
      written = this.emitFrames(data, written);
    }
    return { frames, dimension: this.dimension, data };
  }

  /**
   * End of the signal: every complete frame has already been returned by `push` and a partial last frame is
   * dropped (as `computeFeatures` does), so this returns no frames; the extractor is then reset.
   */
  flush(): FeatureFrames {
    this.reset();
    return { frames: 0, dimension: this.dimension, data: new Float32Array(0) };
  }

  /** Analyse every frame the buffer now holds into `data` from frame `written`; drop samples no longer needed. */
  private emitFrames(data: Float32Array, written: number): number {
    const history = this.analyzer.historySamples;
    const { hopLengthSamples: hop, windowLengthSamples: windowLength } = this.config;
    const span = history + windowLength;
    while (this.nextFrame * hop + windowLength <= this.bufferStart + this.bufferLength) {
      const first = this.nextFrame * hop - history - this.bufferStart;
      for (let i = 0; i < span; i++) this.historyFrame[i] = this.buffer[first + i]!;
      this.analyzer.analyze(this.historyFrame, this.rasta, data, written * this.dimension);
      written++;
      this.nextFrame++;
    }
    const keepFrom = this.nextFrame * hop - history - this.bufferStart;
    if (keepFrom > 0) {
      const dropped = Math.min(keepFrom, this.bufferLength);
      this.buffer.copyWithin(0, dropped, this.bufferLength);
      this.bufferLength -= dropped;
      this.bufferStart += dropped;
    }
    return written;
  }
}
