// The scheduler behind a connected push source (pushSource.ts), a chunk of its own imported when a push source
// connects: it schedules the chunks on the context and hands each utterance's samples to its analysis, in the
// analysis worker (workerUtterances) or on the main thread (utteranceAnalysis.ts mainThreadUtterances, a chunk of
// its own too).
import { SpeechActivityDetector, type SpeechActivityOptions } from '../audio/speechActivity.ts';
import { SpeechFaceError } from '../errors.ts';
import { checkSamples } from '../features/checkSamples.ts';
import type { ModelInfo } from '../inference/loadModel.ts';
import type { AnalysisWorker } from './analysisWorkerClient.ts';
import type { FrameSink } from './frameSink.ts';
import type { StartUtterance, UtteranceAnalysis } from './utteranceAnalysis.ts';

interface Utterance {
  rateHz: number;
  /** Context time of its sample 0, seconds. */
  startTime: number;
  analysis: UtteranceAnalysis;
  activity: SpeechActivityDetector;
}

/** The scheduler behind a connected push source. */
export class PushPlayback {
  /** Context time at which the next appended sample will play, seconds. */
  private nextPlayTime = 0;
  private utterance: Utterance | undefined;
  private readonly nodes = new Set<AudioBufferSourceNode>();
  private generation = 0;
  /** Every utterance's analysis not yet ended or stopped. */
  private readonly analyses = new Set<UtteranceAnalysis>();
  /** Everything appended and ended so far, analysed. */
  private analysed: Promise<void> = Promise.resolve();

  /**
   * @param leadSeconds how far ahead of "now" a new utterance starts playing: the model's look-ahead, so that every
   *   frame is computed before its audio is heard when chunks arrive faster than real time, plus 50 ms for what does
   *   not depend on the model (the first chunk's features and inference, the trip to the analysis worker, the main
   *   thread's coarse `currentTime`)
   */
  constructor(
    private readonly context: AudioContext,
    model: ModelInfo,
    private readonly sink: FrameSink,
    private readonly speech: SpeechActivityOptions,
    /** Where utterances are analysed: the analysis worker, or the main thread. */
    private readonly startUtterance: StartUtterance,
    private readonly leadSeconds = model.sidecar.lookaheadSeconds + 0.05,
  ) {}

  append(samples: Float32Array, sampleRateHz: number): Promise<void> {
    checkSamples(samples, { sampleRateHz, checkRange: true, label: 'the pushed chunk' });
    const now = this.context.currentTime;
    if (this.utterance && (this.utterance.rateHz !== sampleRateHz || this.nextPlayTime < now)) this.endUtterance();
    if (!this.utterance) {
      this.nextPlayTime = Math.max(this.nextPlayTime, now + this.leadSeconds);
      const generation = this.generation;
      const current = (): boolean => generation === this.generation;
      const analysis = this.startUtterance(sampleRateHz, this.nextPlayTime, {
        onFrames: (frames) => current() && this.sink.addFrames(frames),
        onError: (error) => current() && this.sink.reportError(error),
      });
      this.analyses.add(analysis);
      this.utterance = {
        rateHz: sampleRateHz,
        startTime: this.nextPlayTime,
        analysis,
        activity: new SpeechActivityDetector(sampleRateHz, this.speech),
      };
    }
    const utterance = this.utterance;
    if (samples.length === 0) return this.analysed;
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

    this.sink.addSpeechEvents(utterance.activity.push(samples, utterance.startTime));
    return this.track(utterance.analysis.push(buffer.getChannelData(0))); // our copy: the caller may reuse theirs
  }

  flush(): Promise<void> {
    this.endUtterance();
    return this.analysed;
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
    for (const analysis of this.analyses) analysis.stop();
    this.analyses.clear();
    this.utterance = undefined;
    this.nextPlayTime = 0;
    this.sink.truncateFrom(this.context.currentTime - 1); // nothing queued may still show
  }

  queuedSeconds(): number {
    return Math.max(0, this.nextPlayTime - this.context.currentTime);
  }

  /** Ends the current utterance: its analysis computes the last frames. */
  private endUtterance(): void {
    const utterance = this.utterance;
    if (!utterance) return;
    this.utterance = undefined;
    const { analysis } = utterance;
    this.track(analysis.end()).then(() => this.analyses.delete(analysis));
    this.sink.addSpeechEvents(utterance.activity.flush(utterance.startTime));
  }

  /** `step`, which `flush()` (and an empty append) also waits for. */
  private track(step: Promise<void>): Promise<void> {
    const before = this.analysed;
    this.analysed = Promise.all([before, step]).then(() => undefined);
    return step;
  }
}

/** Utterances analysed in the analysis worker: each chunk copied there, its frames back on the context clock. */
export function workerUtterances(worker: AnalysisWorker): StartUtterance {
  return (sampleRateHz, startTime, { onFrames, onError }) => {
    /** The chunks sent, and who waits for each one's analysis (the reply with its `parts`), by number (1, 2, …). */
    let sent = 0;
    const waiting = new Map<number, () => void>();
    let ended: (() => void) | undefined;
    /** Set once the job is over (failed, ended or stopped): nothing more comes back. */
    let closed = false;
    const settleAll = (): void => {
      closed = true;
      for (const resolve of waiting.values()) resolve();
      waiting.clear();
      ended?.();
      ended = undefined;
    };
    const job = worker.utterance(sampleRateHz, startTime, (reply) => {
      if (reply.kind === 'error') {
        onError(new SpeechFaceError(reply.code, reply.problem));
        settleAll();
        return;
      }
      if (reply.frames.length > 0) onFrames(reply.frames);
      const parts = reply.parts ?? 0;
      for (const [part, resolve] of waiting)
        if (part <= parts) {
          resolve();
          waiting.delete(part);
        }
      if (reply.done) settleAll();
    });
    return {
      push: (samples) =>
        new Promise((resolve) => {
          if (closed) return resolve();
          sent += 1;
          waiting.set(sent, resolve);
          job.append([samples.slice()]); // transferred: a copy, the AudioBuffer keeps playing its own
        }),
      end: () =>
        new Promise((resolve) => {
          if (closed) return resolve();
          ended = resolve;
          job.end();
        }),
      stop: () => {
        job.stop();
        settleAll();
      },
    };
  };
}
