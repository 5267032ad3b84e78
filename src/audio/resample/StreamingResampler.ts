import {
  designResamplerFilter,
  DEFAULT_RESAMPLER_SPEC,
  type ResamplerFilter,
  type ResamplerSpec,
} from './resamplerDesign.ts';
import { SpeechFaceError } from '../../errors.ts';

/** Input samples copied into the work buffer per step; bounds the buffer whatever the caller's chunk size. */
const BLOCK_SAMPLES = 4096;

/**
 * A streaming sample-rate converter: polyphase Kaiser-windowed sinc for any integer rates 8–96 kHz, designed by
 * `spec` (default: the training package's scipy resample_poly filter; see resamplerDesign.ts).
 *
 * Output sample n is the band-limited input at time n · fromHz / toHz input samples (time-aligned, zero phase);
 * it is emitted once the input reaches `halfTaps` samples past that instant, so a live stream lags by
 * `latencySeconds`. The output depends only on the input, never on how it was chunked: any chunking followed
 * by `flush` equals `resample()` on the whole signal. Everything is allocated in the constructor; `process`
 * and `flush` write into caller buffers, so it can run in an AudioWorklet's `process()`.
 */
export class StreamingResampler {
  readonly fromHz: number;
  readonly toHz: number;
  /** Input look-ahead a live stream waits for before emitting a sample, seconds. */
  readonly latencySeconds: number;
  readonly filter: ResamplerFilter;

  private readonly taps: number;
  /** Input history, [capacity] samples; `buffer[k]` is input sample `bufferStart + k`. */
  private readonly buffer: Float32Array;
  private readonly zeros: Float32Array;
  private bufferStart = 0;
  private bufferLength = 0;
  /** Integer part of the next output's input time, input samples. */
  private nextInputIndex = 0;
  /** Fractional part of the next output's input time, in units of 1 / phaseDenominator. */
  private nextRemainder = 0;
  private outputsEmitted = 0;
  private inputsReceived = 0;
  private ended = false;

  constructor(fromHz: number, toHz: number, spec: ResamplerSpec = DEFAULT_RESAMPLER_SPEC) {
    this.filter = designResamplerFilter(fromHz, toHz, spec);
    this.fromHz = fromHz;
    this.toHz = toHz;
    this.taps = 2 * this.filter.halfTaps;
    this.latencySeconds = fromHz === toHz ? 0 : this.filter.halfTaps / fromHz;
    this.buffer = new Float32Array(this.taps + BLOCK_SAMPLES);
    this.zeros = new Float32Array(this.taps + 1);
    this.reset();
  }

  /** Forget all input: the next sample pushed is input sample 0 again. */
  reset(): void {
    const { halfTaps } = this.filter;
    // The signal is zero before its first sample: start the history with halfTaps zeros.
    this.buffer.fill(0);
    this.bufferStart = -halfTaps;
    this.bufferLength = halfTaps;
    this.nextInputIndex = 0;
    this.nextRemainder = 0;
    this.outputsEmitted = 0;
    this.inputsReceived = 0;
    this.ended = false;
  }

  /** Most samples that `process` can write for `inputLength` input samples: size `output` with it. */
  maxOutputLength(inputLength: number): number {
    return Math.ceil((inputLength * this.toHz) / this.fromHz) + 1;
  }

  /** Most samples that `flush` can write. */
  maxFlushLength(): number {
    return this.maxOutputLength(this.taps) + 1;
  }

  /** Output samples a whole signal of `inputLength` samples gives (what `process` + `flush` write in total). */
  totalOutputLength(inputLength: number): number {
    return Math.ceil((inputLength * this.toHz) / this.fromHz);
  }

  /**
   * Consume `input` (any length, at fromHz) and write the output samples now complete into `output`, from
   * index 0; returns how many. `output.length` must be at least `maxOutputLength(input.length)`.
   */
  process(input: Float32Array, output: Float32Array): number {
    this.checkWritable(output, this.maxOutputLength(input.length), 'process');
    this.inputsReceived += input.length;
    return this.consume(input, input.length, output, Number.POSITIVE_INFINITY);
  }

  /**
   * End of the signal: write the samples still owed (their look-ahead is taken as silence) into `output`
   * and return how many. Call `reset()` before reusing the resampler.
   */
  flush(output: Float32Array): number {
    this.checkWritable(output, this.maxFlushLength(), 'flush');
    const owed = this.totalOutputLength(this.inputsReceived) - this.outputsEmitted;
    const written = owed > 0 ? this.consume(this.zeros, this.zeros.length, output, owed) : 0;
    this.ended = true;
    return written;
  }

  private checkWritable(output: Float32Array, needed: number, method: string): void {
    if (this.ended) {
      throw new SpeechFaceError('STREAM_ENDED', `StreamingResampler.${method}() was called after flush()`);
    }
    if (output.length < needed) {
      throw new SpeechFaceError(
        'OUTPUT_BUFFER_TOO_SMALL',
        `StreamingResampler.${method}() needs an output buffer of at least ${needed} samples, got ${output.length}`,
      );
    }
  }

  /** Append `length` samples of `input` block by block, emitting up to `limit` outputs; returns the count. */
  private consume(input: Float32Array, length: number, output: Float32Array, limit: number): number {
    const { halfTaps, inputStep, phaseDenominator } = this.filter;
    const wholeStep = Math.floor(inputStep / phaseDenominator);
    const remainderStep = inputStep % phaseDenominator;
    const identity = this.fromHz === this.toHz;
    let written = 0;
    let consumed = 0;
    while (consumed < length && written < limit) {
      const copied = Math.min(length - consumed, this.buffer.length - this.bufferLength);
      // A loop, not set(subarray()): no view object allocated per audio block.
      for (let i = 0; i < copied; i++) this.buffer[this.bufferLength + i] = input[consumed + i]!;
      this.bufferLength += copied;
      consumed += copied;
      const lastAvailable = this.bufferStart + this.bufferLength - 1;
      // Output n needs input samples up to floor(t_n) + halfTaps (identity: up to floor(t_n)).
      while (written < limit && this.nextInputIndex + (identity ? 0 : halfTaps) <= lastAvailable) {
        output[written++] = identity
          ? (this.buffer[this.nextInputIndex - this.bufferStart] ?? 0)
          : this.interpolate(this.nextInputIndex - halfTaps + 1 - this.bufferStart, this.nextRemainder);
        this.outputsEmitted++;
        this.nextInputIndex += wholeStep;
        this.nextRemainder += remainderStep;
        if (this.nextRemainder >= phaseDenominator) {
          this.nextRemainder -= phaseDenominator;
          this.nextInputIndex++;
        }
      }
      // Keep only the history the next output reads (from floor(t) − halfTaps + 1 on).
      const keepFrom = Math.min(this.nextInputIndex - halfTaps + 1 - this.bufferStart, this.bufferLength);
      if (keepFrom > 0) {
        this.buffer.copyWithin(0, keepFrom, this.bufferLength);
        this.bufferLength -= keepFrom;
        this.bufferStart += keepFrom;
      }
    }
    return written;
  }

  /** One output sample: the kernel row(s) for this remainder dotted with the taps starting at buffer[first]. */
  private interpolate(first: number, remainder: number): number {
    const { coefficients, exactPhases, phaseCount, phaseDenominator } = this.filter;
    const taps = this.taps;
    const buffer = this.buffer;
    if (exactPhases) {
      const row = remainder * taps;
      let sum = 0;
      // Hot loop: indices are in range by construction.
      for (let m = 0; m < taps; m++) sum += coefficients[row + m]! * buffer[first + m]!;
      return sum;
    }
    const position = (remainder * (phaseCount - 1)) / phaseDenominator;
    const lower = Math.floor(position);
    const weight = position - lower;
    const rowA = lower * taps;
    const rowB = rowA + taps;
    let sum = 0;
    for (let m = 0; m < taps; m++) {
      const coefficient = coefficients[rowA + m]! * (1 - weight) + coefficients[rowB + m]! * weight;
      sum += coefficient * buffer[first + m]!;
    }
    return sum;
  }
}
