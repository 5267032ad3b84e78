// What opening a source needs from its SpeechFace, and what it gives back: the one interface every source kind's
// module implements (`open…Source(source, wiring)`), so SpeechFace wires no source itself.
import type { SpeechActivityOptions } from '../audio/speechActivity.ts';
import type { LoadedModel, ModelInfo } from '../inference/loadModel.ts';
import type { AnalysisWorker } from './analysisWorkerClient.ts';
import type { FrameSink } from './frameSink.ts';

/** SpeechFaceOptions.liveCapture's values. */
export const LIVE_CAPTURE_MODES = ['auto', 'worklet'] as const;
export type LiveCaptureMode = (typeof LIVE_CAPTURE_MODES)[number];

export interface SourceWiring {
  readonly context: AudioContext;
  /** The source's model: its sidecar and timing (loaded in the analysis worker, or on the main thread). */
  readonly model: ModelInfo;
  /**
   * The model loaded on the main thread, for a source analysed there (no worker): loaded at the first call (a chunk of
   * its own: the model loader and onnxruntime-web), once.
   */
  mainThreadModel(): Promise<LoadedModel>;
  /**
   * Which capture a MediaStream (microphone, stream) gets: 'auto' (default: its track read in the analysis Worker
   * where the browser has MediaStreamTrackProcessor, else the worklet) or 'worklet' (always the capture worklet).
   */
  readonly liveCapture?: LiveCaptureMode | undefined;
  /** URL of the capture AudioWorklet module (live sources). */
  readonly workletUrl: string;
  /** Seconds the capture worklet module may take to load. */
  readonly loadTimeoutSeconds: number;
  /** Where frames, speech events, timings and errors go. */
  readonly sink: FrameSink;
  readonly speech: SpeechActivityOptions;
  /**
   * The model's analysis worker (started by `create()`; undefined inside once the SpeechFace is disposed), or
   * undefined: features and inference run on the main thread.
   */
  readonly analysis?: (() => Promise<AnalysisWorker | undefined>) | undefined;
}

/** An opened source. `release()` stops it and frees what it opened (nodes, tracks); it may be called once. */
export type Connection =
  | {
      readonly mode: 'live';
      /**
       * The live path's algorithmic latency, s: the worklet's at this context's rate (liveCapture.ts
       * liveAlgorithmicSeconds), or the track capture's at the track's (trackCapture.ts trackAlgorithmicSeconds).
       */
      readonly algorithmicSeconds: number;
      /** The capture (worklet or track); stopped by `release`. */
      readonly capture: { stop(): void };
      readonly release: () => void;
      /** Seconds the sound is delayed by so the face keeps up (media elements), or undefined (measured lag). */
      readonly displayDelaySeconds: number | undefined;
    }
  | { readonly mode: 'playback'; readonly release: () => void };
