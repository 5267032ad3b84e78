// Messages between the main thread and the analysis Worker (analysisWorker.ts), which runs the feature code and the
// model off the main thread: the live capture worklet's port is handed to it, and whole recordings are sent to it
// to analyse in blocks. Frames come back with their times on the caller's clock; the main thread only shows them.
import type { SpeechActivityOptions, SpeechEvent } from '../audio/speechActivity.ts';
import type { SpeechFaceErrorCode } from '../errors.ts';
import type { ModelFrame } from '../inference/fapStream.ts';
import type { ModelInfo, ModelSource } from '../inference/loadModel.ts';
import type { OnnxRuntimeLocation } from './workerOnnxRuntime.ts';

/** The model as the worker loads it: absolute URLs (the worker's own URL is not the page's) or the bytes. */
export type WorkerModelSource =
  | { sidecarUrl: string; onnxUrl?: string; sequenceOnnxUrl?: string; streamingOnnxUrl?: string }
  | Extract<ModelSource, { sidecar: unknown }>;

export type AnalysisCommand =
  | {
      kind: 'init';
      /** The models to load (one onnxruntime-web, a session each); jobs name theirs by its index here. */
      models: WorkerModelSource[];
      /** onnxruntime-web's runtime files, absolute (see OnnxRuntimeOptions.wasmPaths); undefined: its default. */
      wasmPaths: string | { wasm?: string; mjs?: string } | undefined;
      /** Where the worker imports onnxruntime-web from when no bundler bundled it in (workerOnnxRuntime.ts). */
      onnxRuntime: OnnxRuntimeLocation;
      timeoutSeconds: number;
    }
  /**
   * Live capture `id`: `port` is the capture worklet's (its CaptureMessages arrive there, one per output frame);
   * frames are stamped on the capture clock (the message's captureStartTime).
   */
  | { kind: 'live-start'; id: number; model: number; port: MessagePort; speech: SpeechActivityOptions }
  /**
   * A whole recording `id` of `totalSamples` samples per channel (default: all of `channels`), its first part
   * `channels` (`[channels][samples]` at `sampleRateHz`, mixed to mono and clipped to ±1 there as `monoSamples`
   * does), the rest in 'append's: analysed in blocks (the first `firstBlockSamples`, then `blockSamples` at a time),
   * each block's frames posted as soon as they are ready, times from sample 0.
   */
  | {
      kind: 'analyse';
      id: number;
      /** The model's index in 'init' `models` (as in every job's first command). */
      model: number;
      channels: Float32Array[];
      sampleRateHz: number;
      firstBlockSamples: number;
      blockSamples: number;
      totalSamples?: number;
      speech: SpeechActivityOptions;
    }
  /**
   * An utterance `id` of a push source (TTS) at `sampleRateHz`, whose sample 0 plays at `startTime` (context
   * seconds): its chunks come in 'append's (mono: `channels[0]`), each analysed after the one before
   * (sources/utteranceAnalysis.ts), its frames posted per block, then a reply with `parts`; 'end' asks for its
   * last frames (the reply with `done`).
   */
  | { kind: 'utterance'; id: number; model: number; sampleRateHz: number; startTime: number }
  /** The next part of recording or utterance `id` (`[channels][samples]`, in order after the parts before it). */
  | { kind: 'append'; id: number; channels: Float32Array[] }
  /** The end of utterance `id`. */
  | { kind: 'end'; id: number }
  /** Stops job `id` (a live capture's port is closed; an analysis stops after its current block). */
  | { kind: 'stop'; id: number };

export type AnalysisReply =
  /** The models loaded and checked, in 'init' order (sidecar and timing: all the main thread needs of each). */
  | { kind: 'ready'; models: ModelInfo[] }
  /**
   * `modelFailed`: a model itself failed (a download, its sidecar, its network, onnxruntime-web's wasm): loading it
   * on the main thread would fail the same way; false: the Worker could not import onnxruntime-web.
   */
  | { kind: 'failed'; code: SpeechFaceErrorCode; problem: string; modelFailed: boolean }
  | {
      kind: 'frames';
      id: number;
      frames: ModelFrame[];
      speechEvents: SpeechEvent[];
      /** Live: the worker's time from the chunk's arrival to its frames, s. */
      processingSeconds: number;
      /** Live: AudioContext time (s) at which the worklet posted the chunk that completed these frames. */
      postedAtTime: number;
      /** Analysis: every frame of the recording has been posted. */
      done: boolean;
      /** Utterance: its first `parts` appended chunks are analysed and their frames posted (after each chunk). */
      parts?: number;
    }
  | { kind: 'error'; id: number; code: SpeechFaceErrorCode; problem: string };
