// The scheduler behind a connected push source (pushSource.ts): a chunk of its own with the main thread's features
// and inference, imported when a push source connects.
import { StreamingResampler } from '../audio/resample/StreamingResampler.ts';
import { SpeechActivityDetector, type SpeechActivityOptions } from '../audio/speechActivity.ts';
import { checkSamples } from '../features/checkSamples.ts';
import type { FapStream, ModelFrame } from '../inference/fapStream.ts';
import type { LoadedModel } from '../inference/loadModel.ts';
import type { FrameSink } from './frameSink.ts';
import type * as MainThreadAnalysis from './mainThreadAnalysis.ts';

interface Utterance {
  rateHz: number;
  resampler: StreamingResampler;
  stream: FapStream;
  activity: SpeechActivityDetector;
}

/** The scheduler behind a connected push source. */
export class PushPlayback {
  /** Context time at which the next appended sample will play, seconds. */
  private nextPlayTime = 0;
  private utterance: Utterance | undefined;
  private readonly nodes = new Set<AudioBufferSourceNode>();
  private generation = 0;
  private work: Promise<unknown> = Promise.resolve();
  /** Resampling and feature extraction of what was appended, in order (see `analyse`). */
  private analysis: Promise<void> = Promise.resolve();

  /**
   * @param leadSeconds how far ahead of "now" a new utterance starts playing: the model's look-ahead, so that every
   *   frame is computed before its audio is heard when chunks arrive faster than real time, plus 50 ms for what does
   *   not depend on the model (the first chunk's features and inference, the main thread's coarse `currentTime`)
   */
  constructor(
    private readonly context: AudioContext,
    private readonly model: LoadedModel,
    private readonly sink: FrameSink,
    private readonly speech: SpeechActivityOptions,
    /** The main thread's features and inference (a chunk of its own, loaded by openPushSource). */
    private readonly mainThread: typeof MainThreadAnalysis,
    private readonly leadSeconds = model.sidecar.lookaheadSeconds + 0.05,
  ) {}

  append(samples: Float32Array, sampleRateHz: number): Promise<void> {
    checkSamples(samples, { sampleRateHz, checkRange: true, label: 'the pushed chunk' });
    const generation = this.generation;
    const now = this.context.currentTime;
    if (this.utterance && (this.utterance.rateHz !== sampleRateHz || this.nextPlayTime < now)) this.endUtterance();
    if (!this.utterance) {
      this.nextPlayTime = Math.max(this.nextPlayTime, now + this.leadSeconds);
      const stream = this.mainThread.createFapStream(this.model);
      stream.reset(this.nextPlayTime);
      this.utterance = {
        rateHz: sampleRateHz,
        resampler: new StreamingResampler(sampleRateHz, this.model.timing.sampleRateHz),
        stream,
        activity: new SpeechActivityDetector(sampleRateHz, this.speech),
      };
    }
    const utterance = this.utterance;
    if (samples.length === 0) return this.analysis.then(() => this.work).then(() => undefined);
    const buffer = this.context.createBuffer(1, samples.length, sampleRateHz);
    buffer.getChannelData(0).set(samples);
    const node = this.context.createBufferSource();
    node.buffer = buffer;
    node.connect(this.context.destination);
    node.onended = () => {
      this.nodes.delete(node);
      if (this.nodes.size === 0 && !this.utterance) this.sink.sourceEnded();
    };
    node.start(this.nextPlayTime);
    this.nodes.add(node);
    this.nextPlayTime += samples.length / sampleRateHz;

    this.sink.addSpeechEvents(utterance.activity.push(samples, utterance.stream.startTime));
    return this.analyse(utterance, buffer.getChannelData(0), generation); // our copy: the caller may reuse theirs
  }

  flush(): Promise<void> {
    this.endUtterance();
    return this.analysis.then(() => this.work).then(() => undefined);
  }

  interrupt(): void {
    this.generation += 1;
    for (const node of this.nodes) {
      node.onended = null;
      try {
        node.stop();
      } catch {
        // not started
      }
      node.disconnect();
    }
    this.nodes.clear();
    this.utterance = undefined;
    this.nextPlayTime = 0;
    this.sink.truncateFrom(this.context.currentTime - 1); // nothing queued may still show
  }

  queuedSeconds(): number {
    return Math.max(0, this.nextPlayTime - this.context.currentTime);
  }

  /** Ends the current utterance: the resampler's tail and the stream's last frames. */
  private endUtterance(): void {
    const utterance = this.utterance;
    if (!utterance) return;
    this.utterance = undefined;
    const generation = this.generation;
    this.queueAnalysis(async () => {
      const tail = new Float32Array(utterance.resampler.maxFlushLength());
      const count = utterance.resampler.flush(tail);
      this.deliver(utterance.stream.push(tail.subarray(0, count)), generation);
      await this.deliver(utterance.stream.flush(), generation);
    }, generation);
    this.sink.addSpeechEvents(utterance.activity.flush(utterance.stream.startTime));
  }

  /**
   * Resamples and analyses `samples` after everything appended before, ANALYSIS_BLOCK_SAMPLES at a time, each
   * block's inference done before the next block's context windows are made: a chunk of any length (an hour of
   * TTS at once) takes bounded memory besides its own samples, and frames stay in order.
   */
  private analyse(utterance: Utterance, samples: Float32Array, generation: number): Promise<void> {
    const blockSamples = this.mainThread.ANALYSIS_BLOCK_SAMPLES;
    return this.queueAnalysis(async () => {
      for (let start = 0; start < samples.length && generation === this.generation; start += blockSamples) {
        const block = samples.subarray(start, start + blockSamples);
        const resampled = new Float32Array(utterance.resampler.maxOutputLength(block.length));
        const count = utterance.resampler.process(block, resampled);
        await this.deliver(utterance.stream.push(resampled.subarray(0, count)), generation);
      }
    }, generation);
  }

  /** Runs `step` after the analysis queued before it, unless interrupted since; its errors go to the sink. */
  private queueAnalysis(step: () => Promise<void>, generation: number): Promise<void> {
    this.analysis = this.analysis
      .then(() => (generation === this.generation ? step() : undefined))
      .catch((error: unknown) => this.sink.reportError(error));
    return this.analysis;
  }

  private deliver(frames: Promise<ModelFrame[]>, generation: number): Promise<void> {
    const done = frames.then(
      (ready) => {
        if (generation === this.generation) this.sink.addFrames(ready);
      },
      (error: unknown) => this.sink.reportError(error),
    );
    this.work = this.work.then(() => done);
    return done;
  }
}
