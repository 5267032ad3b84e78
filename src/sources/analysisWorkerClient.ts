// The main thread's side of the analysis Worker (analysisWorker.ts): starts one Worker with its own copy of each model
// (one onnxruntime-web import and wasm instance, a session per model) and hands it jobs, a live capture (the
// worklet's port) or a whole recording, each naming its model; replies come back per job.
import type { SpeechActivityOptions } from '../audio/speechActivity.ts';
import { SpeechFaceError } from '../errors.ts';
import type { ModelInfo } from '../inference/loadModel.ts';
import { withTimeout } from '../inference/withTimeout.ts';
import type { AnalysisCommand, AnalysisReply, WorkerModelSource } from './analysisProtocol.ts';
import { resolveOnnxRuntimeUrl } from './workerOnnxRuntime.ts';

export type AnalysisJobReply = Extract<AnalysisReply, { id: number }>;

/** A running job; `stop()` ends it (its replies stop at once) and may be called more than once. */
export interface AnalysisJob {
  stop(): void;
}

/** A recording's analysis: `append` sends its next part (`[channels][samples]`, transferred), in order. */
export interface RecordingJob extends AnalysisJob {
  append(channels: Float32Array[]): void;
}

/** A push source's utterance: `append` sends its next chunk (`[samples]`, transferred), `end` its end. */
export interface UtteranceJob extends RecordingJob {
  end(): void;
}

export interface AnalysisWorkerInit {
  wasmPaths: string | { wasm?: string; mjs?: string } | undefined;
  /** The caller's `onnxRuntimeUrl` (absolute), or undefined: the bundled import, else the page's import map. */
  onnxRuntimeUrl?: string | undefined;
  /** Seconds per loading step inside the worker (loadModel's timeoutSeconds). */
  timeoutSeconds: number;
}

/**
 * The worker at `url`, or the library's own: a `new Worker` of a `new URL` literal relative to `import.meta.url`, in one
 * expression, the pattern Vite, webpack 5 and Parcel recognise and bundle as a worker entry (with its own
 * onnxruntime-web and wasm); `vite.lib.config.ts` keeps it so in dist/ (docs/packaging.md).
 */
function createWorker(url: string | undefined): Worker {
  if (url !== undefined) return new Worker(url, { type: 'module', name: 'speechface-analysis' });
  return new Worker(new URL('./analysisWorker.ts', import.meta.url), { type: 'module', name: 'speechface-analysis' });
}

/** Errors of `AnalysisWorker.start` that are the model's own (see isModelFailure). */
const modelFailures = new WeakSet<object>();

/**
 * Whether `error`, thrown by `AnalysisWorker.start`, is the model's own failure (a download, its sidecar, its
 * network, onnxruntime-web's wasm), which loading it on the main thread would repeat; else the Worker itself did not
 * start (its script, a CSP, onnxruntime-web's module) and the main thread may still load the model.
 */
export function isModelFailure(error: unknown): boolean {
  return typeof error === 'object' && error !== null && modelFailures.has(error);
}

/** Loading steps the worker goes through (its script, the sidecar, the ONNX file, the wasm runtime, the session). */
const LOADING_STEPS = 5;

/** One Worker and its jobs, shared by the models loaded in it (one `AnalysisWorker` each). */
class WorkerHost {
  private nextId = 1;
  private readonly replies = new Map<number, (reply: AnalysisJobReply) => void>();
  private terminated = false;

  constructor(private readonly worker: Worker) {
    worker.onmessage = (event: MessageEvent<AnalysisReply>) => {
      const reply = event.data;
      if (!('id' in reply)) return;
      const onReply = this.replies.get(reply.id);
      if ((reply.kind === 'frames' && reply.done) || reply.kind === 'error') this.replies.delete(reply.id);
      onReply?.(reply);
    };
    worker.onerror = (event) => {
      event.preventDefault();
      const problem = `the analysis worker stopped: ${event.message || 'an uncaught error'}`;
      for (const [id, onReply] of this.replies) onReply({ kind: 'error', id, code: 'INFERENCE_FAILED', problem });
    };
  }

  open(onReply: (reply: AnalysisJobReply) => void): number {
    if (this.terminated) throw new SpeechFaceError('INVALID_STATE', 'the analysis worker was terminated (disposed)');
    const id = this.nextId;
    this.nextId += 1;
    this.replies.set(id, onReply);
    return id;
  }

  /** Whether job `id` still runs (its replies are wanted). */
  running(id: number): boolean {
    return this.replies.has(id);
  }

  /** Stops job `id` (its replies stop at once); nothing where it had already ended. */
  stop(id: number): void {
    if (this.replies.delete(id) && !this.terminated) this.send({ kind: 'stop', id });
  }

  send(command: AnalysisCommand, transfer: Transferable[] = []): void {
    this.worker.postMessage(command, transfer);
  }

  terminate(): void {
    this.terminated = true;
    this.replies.clear();
    this.worker.terminate();
  }
}

/** One model in an analysis Worker (which may hold others: `startShared`); its jobs name it. */
export class AnalysisWorker {
  private constructor(
    private readonly host: WorkerHost,
    /** The model's index in the Worker ('init' `models`). */
    private readonly slot: number,
    /** The model as the worker loaded and checked it. */
    readonly model: ModelInfo,
  ) {}

  /** Starts a Worker at `url` with `model` alone in it; see `startShared`. */
  static async start(
    url: string | undefined,
    init: AnalysisWorkerInit & { model: WorkerModelSource },
  ): Promise<AnalysisWorker> {
    const { model, ...rest } = init;
    const [worker] = await AnalysisWorker.startShared(url, [model], rest);
    return worker!;
  }

  /**
   * Starts one worker at `url` and loads `models` in it (one onnxruntime-web import and wasm instance, a session
   * each): one AnalysisWorker per model, in order, sharing the Worker (`terminate` on any ends it for all). Throws
   * the worker's MODEL_LOAD_FAILED / MODEL_INCOMPATIBLE for any model (`isModelFailure` says whether a model itself
   * failed), or INVALID_OPTIONS when the script itself does not load (a wrong `workerUrl`, a CSP without
   * `worker-src`).
   */
  static async startShared(
    url: string | undefined,
    models: WorkerModelSource[],
    init: AnalysisWorkerInit,
  ): Promise<AnalysisWorker[]> {
    const worker = createWorker(url);
    const where = url ?? 'bundled with the library (analysisWorker.js)';
    let cleanUp = (): void => undefined;
    const ready = new Promise<ModelInfo[]>((resolve, reject) => {
      const onMessage = (event: MessageEvent<AnalysisReply>): void => {
        const reply = event.data;
        if (reply.kind === 'ready') resolve(reply.models);
        else if (reply.kind === 'failed') {
          const error = new SpeechFaceError(reply.code, reply.problem);
          if (reply.modelFailed) modelFailures.add(error);
          reject(error);
        }
      };
      const onError = (event: ErrorEvent): void => {
        event.preventDefault();
        reject(
          new SpeechFaceError(
            'INVALID_OPTIONS',
            `the analysis worker ${where} failed to start (${event.message || 'its script did not load'}); ` +
              'check options.workerUrl, or set options.analysisThread to "main"',
          ),
        );
      };
      worker.addEventListener('message', onMessage);
      worker.addEventListener('error', onError);
      cleanUp = () => {
        worker.removeEventListener('message', onMessage);
        worker.removeEventListener('error', onError);
      };
    });
    // Resolved here, where the page's import map applies (a Worker sees none).
    const { onnxRuntimeUrl, ...rest } = init;
    const onnxRuntime =
      onnxRuntimeUrl !== undefined ? { url: onnxRuntimeUrl } : { resolvedUrl: resolveOnnxRuntimeUrl() };
    const command: AnalysisCommand = { kind: 'init', models, ...rest, onnxRuntime };
    worker.postMessage(command);
    let loaded: ModelInfo[];
    try {
      loaded = await withTimeout(
        ready,
        init.timeoutSeconds * LOADING_STEPS,
        () =>
          new SpeechFaceError(
            'MODEL_LOAD_FAILED',
            `the analysis worker ${where} did not load the model within ${init.timeoutSeconds * LOADING_STEPS} s`,
          ),
      );
    } catch (error) {
      worker.terminate();
      throw error;
    } finally {
      cleanUp();
    }
    const host = new WorkerHost(worker);
    return loaded.map((model, slot) => new AnalysisWorker(host, slot, model));
  }

  /** Analyses what the capture worklet posts on `port` (transferred here: the main thread no longer sees it). */
  live(port: MessagePort, speech: SpeechActivityOptions, onReply: (reply: AnalysisJobReply) => void): AnalysisJob {
    const id = this.host.open(onReply);
    this.host.send({ kind: 'live-start', id, model: this.slot, port, speech }, [port]);
    return this.job(id);
  }

  /**
   * Analyses a recording in blocks: `channels` (transferred: the caller keeps no view of them) is all of it, or its
   * first part when `blocks.totalSamples` says more follows through the job's `append`.
   */
  analyse(
    channels: Float32Array[],
    sampleRateHz: number,
    blocks: { firstBlockSamples: number; blockSamples: number; totalSamples?: number },
    speech: SpeechActivityOptions,
    onReply: (reply: AnalysisJobReply) => void,
  ): RecordingJob {
    const id = this.host.open(onReply);
    const transfer = channels.map((channel) => channel.buffer);
    this.host.send({ kind: 'analyse', id, model: this.slot, channels, sampleRateHz, ...blocks, speech }, transfer);
    return { ...this.job(id), append: this.appender(id) };
  }

  /**
   * Analyses an utterance of a push source at `sampleRateHz` whose sample 0 plays at `startTime` (context seconds):
   * frames on that clock per block, a reply with `parts` after each chunk, the last frames (`done`) after `end`.
   */
  utterance(sampleRateHz: number, startTime: number, onReply: (reply: AnalysisJobReply) => void): UtteranceJob {
    const id = this.host.open(onReply);
    this.host.send({ kind: 'utterance', id, model: this.slot, sampleRateHz, startTime });
    return {
      ...this.job(id),
      append: this.appender(id),
      end: () => {
        if (this.host.running(id)) this.host.send({ kind: 'end', id });
      },
    };
  }

  /** Ends the Worker, for every model in it. */
  terminate(): void {
    this.host.terminate();
  }

  /** Sends job `id`'s next part (transferred) while the job runs. */
  private appender(id: number): (part: Float32Array[]) => void {
    return (part) => {
      if (this.host.running(id))
        this.host.send(
          { kind: 'append', id, channels: part },
          part.map((channel) => channel.buffer),
        );
    };
  }

  private job(id: number): AnalysisJob {
    return { stop: () => this.host.stop(id) };
  }
}
