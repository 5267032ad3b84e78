// The FAP stream: samples at the model's rate in, smoothed FAP frames at the model's rate out, stamped with their
// time. Streaming and batch are the same code: `analyze` is push(all) + flush, so a live stream and the CLI agree.
import { SpeechFaceError } from '../errors.ts';
import type { FapFrame, FapValues } from '../fap/fapFrame.ts';
import { createFapValues } from '../fap/fapFrame.ts';
import { StreamingContextWindows, windowFrameCount } from './contextWindows.ts';
import { StreamingFeatureSequence, type FeatureSegment } from './featureSequence.ts';
import type { FeatureNormalizer, StreamingFeatures } from './featureSource.ts';
import { outputFrameCount } from './windowTiming.ts';
import type { LoadedModel, SequenceCarry } from './loadModel.ts';
import { StreamingSmoother } from './smoothing.ts';

export interface ModelFrame extends FapFrame {
  /** Output frame index n since the stream began; `time = startTime + n / frameRateHz`. */
  index: number;
}

export class FapStream {
  /** Seconds on the caller's clock at which sample 0 of this stream plays (or was captured). */
  startTime = 0;
  /** The model's input as it completes: one window per output frame, or runs of frames for the sequence model. */
  private readonly windows: StreamingContextWindows | StreamingFeatureSequence;
  private readonly smoother: StreamingSmoother;
  private readonly faps: readonly number[];
  private samplesReceived = 0;
  private smoothedEmitted = 0;
  private pending: Promise<unknown> = Promise.resolve();
  /** The streaming model's state after the last segment run (docs/contract.md, "Streaming model"). */
  private readonly carry: SequenceCarry = { state: undefined };
  private generation = 0;

  constructor(
    private readonly model: LoadedModel,
    private readonly features: StreamingFeatures,
    private readonly normalizer: FeatureNormalizer,
  ) {
    if (features.dimension !== model.sidecar.featureDimension)
      throw new RangeError(
        `features give ${features.dimension} values per frame, the model reads ${model.sidecar.featureDimension}`,
      );
    // Feature code handed in may have seen another signal: start it clean.
    features.reset();
    normalizer.reset();
    const dimension = model.sidecar.featureDimension;
    this.windows =
      model.runSequence && model.sequenceFramesPerOutput
        ? new StreamingFeatureSequence(model.timing, dimension, model.sequenceFramesPerOutput)
        : new StreamingContextWindows(model.timing, dimension);
    this.faps = model.sidecar.output.faps;
    this.smoother = new StreamingSmoother(this.faps, model.smoothing);
  }

  /** Samples pushed so far, at the model's rate. */
  get receivedSamples(): number {
    return this.samplesReceived;
  }

  /**
   * Appends samples at the model's rate; resolves with the FAP frames that became complete. Calls are
   * serialised: frames always come out in order even when pushes overlap.
   */
  push(samples: Float32Array): Promise<ModelFrame[]> {
    this.samplesReceived += samples.length;
    // Features are extracted synchronously so their order follows the calls; only inference waits.
    this.addFeatureFrames(this.features.push(samples));
    const ready = this.windows.takeReady();
    return this.enqueue(ready, false);
  }

  /** End of the signal: resolves with the remaining frames (edges clamped), exactly the batch result. */
  flush(): Promise<ModelFrame[]> {
    this.addFeatureFrames(this.features.flush());
    const total = outputFrameCount(this.samplesReceived, this.model.timing);
    const ready = this.windows.takeReady(total);
    return this.enqueue(ready, true);
  }

  /** Starts a new signal (after an interrupt): forgets samples, features, windows and smoothing. */
  reset(startTime = 0): void {
    this.features.reset();
    this.normalizer.reset();
    this.windows.reset();
    this.smoother.reset();
    this.samplesReceived = 0;
    this.smoothedEmitted = 0;
    this.startTime = startTime;
    this.generation += 1;
  }

  private addFeatureFrames(raw: Float32Array): void {
    if (raw.length === 0) return;
    const dimension = this.features.dimension;
    const normalized = this.normalizer.normalize(raw);
    for (let offset = 0; offset < normalized.length; offset += dimension)
      this.windows.push(normalized.subarray(offset, offset + dimension));
  }

  /** `[count, outputDimension]` model outputs of `ready`: one batch of windows, or one call per run of frames. */
  private async infer(ready: ReadyInput): Promise<Float32Array> {
    if ('windows' in ready) return this.model.run(ready.windows, ready.count);
    const { segments } = ready;
    if (segments.length === 1) return this.runSegment(segments[0]!);
    const outputs = new Float32Array(ready.count * this.model.decoder.outputDimension);
    let offset = 0;
    for (const segment of segments) {
      const part = await this.runSegment(segment);
      outputs.set(part, offset);
      offset += part.length;
    }
    return outputs;
  }

  /** One sequence-model call; a segment that continues the last one run carries its state on. */
  private async runSegment(segment: FeatureSegment): Promise<Float32Array> {
    if (!segment.continuesPrevious) this.carry.state = undefined;
    try {
      return await this.model.runSequence!(segment.frames, segment.frameCount, this.carry);
    } catch (error) {
      this.carry.state = undefined; // stale now: the next segment computes its whole run
      throw error;
    }
  }

  /** Runs inference after every earlier call; a call from before a `reset` resolves with no frames. */
  private enqueue(ready: ReadyInput, final: boolean): Promise<ModelFrame[]> {
    const generation = this.generation;
    const run = this.pending.then(async (): Promise<ModelFrame[]> => {
      if (generation !== this.generation) return [];
      const { decoder } = this.model;
      let outputs: Float32Array;
      try {
        outputs = await this.infer(ready);
      } finally {
        // The model has read the segments: their buffers take later ones.
        if ('segments' in ready && this.windows instanceof StreamingFeatureSequence)
          this.windows.release(ready.segments);
      }
      if (generation !== this.generation) return [];
      // Inputs are finite (checked samples, checked features): a NaN/∞ output is a broken model, never a face.
      const bad = outputs.findIndex((value) => !Number.isFinite(value));
      if (bad >= 0)
        throw new SpeechFaceError(
          'INFERENCE_FAILED',
          `the model gave ${outputs[bad]} for output ${bad % decoder.outputDimension} of frame ` +
            `${ready.firstOutputFrame + Math.floor(bad / decoder.outputDimension)}; its weights are not finite or ` +
            'it overflows',
        );
      const smoothed: FapValues[] = [];
      for (let k = 0; k < ready.count; k += 1) {
        const values = createFapValues();
        decoder.decode(outputs.subarray(k * decoder.outputDimension, (k + 1) * decoder.outputDimension), values);
        smoothed.push(...this.smoother.push(values));
      }
      if (final) smoothed.push(...this.smoother.flush());
      const rate = this.model.sidecar.output.frameRateHz;
      return smoothed.map((values) => {
        const index = this.smoothedEmitted;
        this.smoothedEmitted += 1;
        return { index, time: this.startTime + index / rate, values };
      });
    });
    this.pending = run.catch(() => undefined);
    return run;
  }
}

type ReadyInput = ReturnType<StreamingContextWindows['takeReady']> | ReturnType<StreamingFeatureSequence['takeReady']>;

/** Input values per window, for callers sizing buffers. */
export function windowValueCount(model: LoadedModel): number {
  return windowFrameCount(model.timing) * model.sidecar.featureDimension;
}
