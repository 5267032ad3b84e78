// One utterance of a push source (TTS) analysed as its chunks arrive: resampled to the model's rate and fed to the
// FAP stream ANALYSIS_BLOCK_SAMPLES at a time, each block's inference done before the next block's features, so a
// chunk of any length (an hour of TTS at once) takes bounded memory besides its own samples. The same code runs in
// the analysis worker and, where there is none, on the main thread (mainThreadAnalysis.ts), so both give the same
// frames.
import { StreamingResampler } from '../audio/resample/StreamingResampler.ts';
import { ANALYSIS_BLOCK_SAMPLES, createFapStream } from '../inference/analyzeAudio.ts';
import type { ModelFrame } from '../inference/fapStream.ts';
import type { LoadedModel } from '../inference/loadModel.ts';

export interface UtteranceAnalyser {
  /**
   * Analyses the utterance's next `samples` (mono, at its rate), after every call before; `onFrames` gets each
   * block's frames (context time of their sound) as they are ready. Stops between blocks once `stopped()` says so.
   */
  push(samples: Float32Array, onFrames: (frames: ModelFrame[]) => void, stopped?: () => boolean): Promise<void>;
  /** The end of the utterance: the resampler's tail and the stream's last frames. */
  end(): Promise<ModelFrame[]>;
}

/** The analyser of an utterance at `sampleRateHz` whose sample 0 plays at `startTime` (context seconds). */
export function utteranceAnalyser(model: LoadedModel, sampleRateHz: number, startTime: number): UtteranceAnalyser {
  const resampler = new StreamingResampler(sampleRateHz, model.timing.sampleRateHz);
  const stream = createFapStream(model);
  stream.reset(startTime);
  let queue: Promise<unknown> = Promise.resolve();
  const after = <T>(step: () => Promise<T>): Promise<T> => {
    const run = queue.then(step);
    queue = run.catch(() => undefined);
    return run;
  };
  return {
    push: (samples, onFrames, stopped = () => false) =>
      after(async () => {
        for (let start = 0; start < samples.length && !stopped(); start += ANALYSIS_BLOCK_SAMPLES) {
          const block = samples.subarray(start, start + ANALYSIS_BLOCK_SAMPLES);
          const resampled = new Float32Array(resampler.maxOutputLength(block.length));
          const count = resampler.process(block, resampled);
          onFrames(await stream.push(resampled.subarray(0, count)));
        }
      }),
    end: () =>
      after(async () => {
        const tail = new Float32Array(resampler.maxFlushLength());
        const count = resampler.flush(tail);
        const frames = await stream.push(tail.subarray(0, count));
        return [...frames, ...(await stream.flush())];
      }),
  };
}

/** Where a push source's utterance is analysed (the analysis worker, or the main thread), as PushPlayback uses it. */
export interface UtteranceAnalysis {
  /** Analyses the next chunk (mono at the utterance's rate); resolves once its frames went to `onFrames`, or failed. */
  push(samples: Float32Array): Promise<void>;
  /** The utterance's end: resolves once its last frames went to `onFrames`, or failed. */
  end(): Promise<void>;
  /** Stops it (an interrupt): nothing more is delivered, and what was pending resolves. */
  stop(): void;
}

/** What an utterance's analysis delivers to: its frames (context time of their sound) and its one failure. */
export interface UtteranceOutput {
  onFrames(frames: ModelFrame[]): void;
  onError(error: unknown): void;
}

/** Starts the analysis of an utterance at `sampleRateHz` whose sample 0 plays at `startTime` (context seconds). */
export type StartUtterance = (sampleRateHz: number, startTime: number, output: UtteranceOutput) => UtteranceAnalysis;

/** Utterances analysed on the main thread (a chunk of its own: mainThreadAnalysis.ts), one after another. */
export function mainThreadUtterances(model: LoadedModel): StartUtterance {
  let queue: Promise<void> = Promise.resolve();
  const after = (step: () => Promise<void>): Promise<void> => (queue = queue.then(step));
  return (sampleRateHz, startTime, { onFrames, onError }) => {
    const analyser = utteranceAnalyser(model, sampleRateHz, startTime);
    let stopped = false;
    const stoppedNow = (): boolean => stopped;
    const guarded = (step: () => Promise<void>): Promise<void> =>
      after(() => (stopped ? Promise.resolve() : step().catch((error: unknown) => onError(error))));
    return {
      push: (samples) => guarded(() => analyser.push(samples, (frames) => stopped || onFrames(frames), stoppedNow)),
      end: () => guarded(async () => onFrames(await analyser.end())),
      stop: () => {
        stopped = true;
      },
    };
  };
}
