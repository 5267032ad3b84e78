// The public runtime: `SpeechFace.create(options)` loads a model, `connect(source)` feeds it speech, and the
// caller's render loop calls `update(deltaTime)` for the FAP frame to show now. See docs/api-runtime.md.
import captureWorkletUrl from './audio/captureWorklet.ts?worker&url';
import { DEFAULT_SPEECH_ACTIVITY, type SpeechActivityOptions, type SpeechEvent } from './audio/speechActivity.ts';
import { SpeechFaceError, isSpeechFaceError } from './errors.ts';
import type { DrivenFapFrame } from './fap/fapFrame.ts';
import { clampToFapLimits } from './fap/fapLimits.ts';
import { SpeechOutputFrame } from './fap/speechOutputFrame.ts';
import type { ModelFrame } from './inference/fapStream.ts';
import { FapTimeline } from './inference/fapTimeline.ts';
import type { LoadedModel, ModelInfo, ModelSource } from './inference/loadModel.ts';
import {
  MODEL_KINDS,
  resolveModelChoice,
  sameModelSource,
  type ModelChoice,
  type ModelKind,
} from './inference/modelChoice.ts';
import { DEFAULT_LOAD_TIMEOUT_SECONDS, withTimeout } from './inference/withTimeout.ts';
import type { WorkerModelSource } from './sources/analysisProtocol.ts';
import { AnalysisWorker, isModelFailure } from './sources/analysisWorkerClient.ts';
import { LIVE_CAPTURE_MODES, type Connection, type LiveCaptureMode, type SourceWiring } from './sources/connection.ts';
import type { FrameSink } from './sources/frameSink.ts';
import { modelKindOf, openSource, type SpeechSource } from './sources/speechSource.ts';

export const SPEECH_FACE_STATES = ['idle', 'running', 'suspended', 'disposed'] as const;
/**
 * `idle` (no source; a SpeechFace starts here once `create` resolves) ⇄ `running` (a source connected) →
 * `disposed`; `suspended` while the AudioContext is suspended (autoplay policy) with a source connected.
 */
export type SpeechFaceState = (typeof SPEECH_FACE_STATES)[number];

export interface SpeechFaceOptions {
  /**
   * The model of every source (sidecar URL, `{ sidecarUrl, onnxUrl? }`, `{ sidecar, onnx }`, or a shipped model's
   * name: 'live', 'playback' or 'default'), or one per kind of source: `{ live?, playback? }` (`live`: microphone,
   * MediaStream, media element; `playback`: bufferSource, pushSource). Default: the shipped model of each kind
   * ('live', 'playback'), next to this code (import.meta.url). `create()` loads every model it names (one named
   * twice loads once).
   */
  model?: ModelChoice;
  /** onnxruntime-web's wasm files: a folder URL ending in '/' or `{ wasm, mjs }`. Default: next to onnxruntime-web's module. */
  wasmPaths?: string | { wasm?: string; mjs?: string };
  /**
   * Inference threads of the main thread's session (with `analysisThread: 'main'`, or where the analysis Worker does
   * not start); default 1, or up to 4 on a crossOriginIsolated page. The analysis Worker always runs one.
   */
  numThreads?: number;
  /** URL of the capture AudioWorklet module. Default: the one bundled with the library. */
  workletUrl?: string | URL;
  /**
   * Where features and inference run: 'worker' (default where Worker exists: the models load in one module Worker
   * during `create()` (one onnxruntime-web, a session per model), and the main thread loads no model code and
   * creates no onnxruntime session; live input goes to it straight from the capture, recordings and TTS chunks are
   * analysed there while they play) or 'main' (the page's main thread, as where there is no Worker or it does not
   * start).
   */
  analysisThread?: AnalysisThread;
  /**
   * How the microphone is captured: 'auto' (default: with `analysisThread: 'worker'` in a browser that has
   * MediaStreamTrackProcessor, Chromium, its audio track is read in the analysis Worker, with no AudioWorklet;
   * elsewhere the capture worklet) or 'worklet' (always the capture worklet). A page's MediaStream and media
   * elements always use the worklet (docs/api-runtime.md, "Which capture runs where").
   */
  liveCapture?: LiveCaptureMode;
  /** URL of the analysis Worker module (a module worker). Default: the one bundled with the library. */
  workerUrl?: string | URL;
  /**
   * URL of onnxruntime-web's module (`dist/ort.wasm.bundle.min.mjs`) for the analysis Worker. Default: what your
   * bundler bundled into the Worker, else the page's import map entry for `onnxruntime-web/wasm` (a Worker sees no
   * import map, so the main thread resolves it).
   */
  onnxRuntimeUrl?: string | URL;
  /** An AudioContext to use (and not close on dispose). Default: a new one with latencyHint 'interactive'. */
  audioContext?: AudioContext;
  /** Speech start / end thresholds (dBFS of 10 ms RMS) and hangover (s). */
  speech?: Partial<SpeechActivityOptions>;
  /** Time constant (s) with which the face returns to rest when no frame covers the present. Default 0.08. */
  restSeconds?: number;
  /**
   * Seconds each loading step may take (fetching the sidecar and the ONNX file, onnxruntime-web's wasm runtime)
   * before `create()` fails with MODEL_LOAD_FAILED naming the URL; > 0, or Infinity. Default 30.
   */
  loadTimeoutSeconds?: number;
  /**
   * Seconds `connect()` waits for a suspended AudioContext to report 'running' (its 'statechange' event) after
   * `context.resume()`, before it fails with AUDIO_CONTEXT_SUSPENDED; > 0, or Infinity. Default 3.
   */
  resumeTimeoutSeconds?: number;
  /**
   * Abandons `create()` while it loads: it rejects with INVALID_STATE and releases whatever it opened (the model's
   * session, the AudioContext it made). There is no SpeechFace to `dispose()` until `create()` resolves.
   */
  signal?: AbortSignal;
}

export const ANALYSIS_THREADS = ['worker', 'main'] as const;
/** Where features and inference run; see `SpeechFaceOptions.analysisThread`. */
export type AnalysisThread = (typeof ANALYSIS_THREADS)[number];

/** Default of `resumeTimeoutSeconds`: a slow device takes hundreds of ms to start its audio output. */
export const DEFAULT_RESUME_TIMEOUT_SECONDS = 3;

/** Seconds; see docs/api-runtime.md. */
export interface RuntimeLatency {
  /**
   * Look-ahead + resampler delay + the live capture's framing (the worklet's render quantum, or the track capture's
   * 10 ms frame and its 2 ms wake margin); 0 for playback (analysed ahead).
   */
  algorithmicSeconds: number;
  /** Measured time from a live chunk's arrival (at the analysis worker, or the main thread) to its frames (moving average). */
  processingSeconds: number;
  /** The AudioContext's output latency (what the listener hears is this late). */
  outputSeconds: number;
  /** How far the shown face lags the sound it represents: measured for live input, 0 for synced playback. */
  totalSeconds: number;
}

export interface SpeechFaceEvents {
  /** A model frame became current (emitted during `update`). */
  frame: ModelFrame;
  speechstart: { time: number };
  speechend: { time: number };
  statechange: { state: SpeechFaceState };
  error: SpeechFaceError;
  /** The source ended: a buffer or push queue played out, or a live stream's tracks ended (then state 'idle'). */
  sourceend: Record<string, never>;
}

type Listener<K extends keyof SpeechFaceEvents> = (event: SpeechFaceEvents[K]) => void;

/** Weight of a new processing-time measurement in its moving average. */
const MOVING_AVERAGE_WEIGHT = 0.1;
/** Per live chunk (~10 ms), how much of the gap to a lower frame delay the display delay gives back. */
const DELAY_DECAY_WEIGHT = 0.01;
/**
 * Seconds: a step back of the display clock shorter than this is timestamp jitter, which `update` holds over; a
 * longer one (none seen in Chromium or Firefox) is taken as the clock. Chromium's steps under load are ~3 ms.
 */
const MAX_HELD_CLOCK_STEP_SECONDS = 0.1;

/** A model's frames on the clock and the frame `update` returns; one per loaded model (their FAPs and rates differ). */
interface ModelView {
  readonly timeline: FapTimeline;
  readonly output: SpeechOutputFrame;
}

export class SpeechFace {
  readonly context: AudioContext;
  /**
   * The model each kind of source is analysed with, its sidecar and timing (the same object where one model serves
   * both).
   */
  readonly models: Readonly<Record<ModelKind, ModelInfo>>;
  /**
   * Each model's handle in the analysis worker (one Worker for all), started by `create()`; a model without one is
   * analysed on the main thread.
   */
  private readonly workers: ReadonlyMap<ModelInfo, AnalysisWorker>;
  /** Each model loaded on the main thread: by `create()` where it has no worker, else by the first source that asks. */
  private readonly mainThreadModels: Map<ModelInfo, Promise<LoadedModel>>;
  /** Loads a model on the main thread (the model loader and onnxruntime-web: a chunk of their own). */
  private readonly loadOnMainThread: (model: ModelInfo) => Promise<LoadedModel>;
  private currentState: SpeechFaceState = 'idle';
  private connection: Connection | undefined;
  /** The kind of the source connected last (`live` before the first connect). */
  private currentKind: ModelKind = 'live';
  private readonly views: Map<ModelInfo, ModelView>;
  private readonly speechOptions: SpeechActivityOptions;
  private readonly workletUrl: string;
  private readonly liveCapture: LiveCaptureMode;
  private readonly loadTimeoutSeconds: number;
  private readonly resumeTimeoutSeconds: number;
  private disposal: Promise<void> | undefined;
  private readonly ownsContext: boolean;
  private readonly listeners = new Map<keyof SpeechFaceEvents, Set<Listener<never>>>();
  private pendingSpeechEvents: SpeechEvent[] = [];
  private lastEmittedFrameTime = -Infinity;
  /** `update`'s last display time, context seconds. */
  private lastDisplayTime = -Infinity;
  private measuredProcessing = 0;
  private measuredFrameDelay: number | undefined;
  private connectGeneration = 0;

  private constructor(
    opened: Record<ModelKind, OpenedModel>,
    loadOnMainThread: (model: ModelInfo) => Promise<LoadedModel>,
    context: AudioContext,
    ownsContext: boolean,
    options: ValidOptions,
  ) {
    const models = { live: opened.live.model, playback: opened.playback.model };
    this.models = models;
    const distinct = [...new Set(MODEL_KINDS.map((kind) => opened[kind]))];
    this.workers = new Map(distinct.flatMap(({ model, worker }) => (worker ? [[model, worker] as const] : [])));
    this.mainThreadModels = new Map(
      distinct.flatMap(({ model, loaded }) => (loaded ? [[model, Promise.resolve(loaded)] as const] : [])),
    );
    this.loadOnMainThread = loadOnMainThread;
    this.context = context;
    this.ownsContext = ownsContext;
    this.views = new Map(
      MODEL_KINDS.map((kind) => models[kind]).map((model) => [
        model,
        {
          timeline: new FapTimeline(model.sidecar.output.faps, 1 / model.sidecar.output.frameRateHz),
          output: new SpeechOutputFrame(model.sidecar.output.faps, options.restSeconds),
        },
      ]),
    );
    this.speechOptions = options.speech;
    this.workletUrl = options.workletUrl;
    this.liveCapture = options.liveCapture;
    this.loadTimeoutSeconds = options.loadTimeoutSeconds;
    this.resumeTimeoutSeconds = options.resumeTimeoutSeconds;
    context.addEventListener('statechange', this.onContextStateChange);
  }

  /** The model of the source connected last (the `live` model before the first connect); see `models`. */
  get model(): ModelInfo {
    return this.models[this.currentKind];
  }

  /** The current model's frames on the clock. */
  private get timeline(): FapTimeline {
    return this.views.get(this.model)!.timeline;
  }

  /** The current model's frame that `update` returns. */
  private get output(): SpeechOutputFrame {
    return this.views.get(this.model)!.output;
  }

  /**
   * Loads the models (the `live` and the `playback` one, in parallel; once where they are the same), in one
   * analysis worker (or on the main thread: `analysisThread`), and prepares audio; resolves in state 'idle'. Throws
   * INVALID_OPTIONS, MODEL_LOAD_FAILED, MODEL_INCOMPATIBLE, or INVALID_STATE when `options.signal` aborts it (then
   * nothing it opened stays open).
   */
  static async create(options: SpeechFaceOptions = {}): Promise<SpeechFace> {
    const valid = validateOptions(options);
    const signal = options.signal;
    const checkAborted = (): void => {
      if (signal?.aborted) throw createAborted();
    };
    checkAborted();
    const loadOptions = {
      ...(options.wasmPaths !== undefined ? { wasmPaths: options.wasmPaths } : {}),
      ...(options.numThreads !== undefined ? { numThreads: options.numThreads } : {}),
      timeoutSeconds: valid.loadTimeoutSeconds,
    };
    const loadOnMainThread = async (source: ModelSource): Promise<LoadedModel> =>
      (await import('./inference/loadModel.ts')).loadModel(source, loadOptions);
    // The models in one analysis worker, which loads and checks them (the main thread then loads no model code and
    // creates no onnxruntime session; the first connect of any source finds its model ready there); else, where
    // there is no Worker or it does not start, on the main thread. A model that fails in the worker fails create().
    const oneModel = sameModelSource(valid.models.live, valid.models.playback);
    const sources = oneModel ? [valid.models.live] : [valid.models.live, valid.models.playback];
    const inWorker =
      valid.analysisThread === 'worker'
        ? await untilAborted(startAnalysisWorker(sources, valid, options), signal, (workers) =>
            workers?.[0]?.terminate(),
          )
        : undefined;
    const open = async (source: ModelSource, index: number): Promise<OpenedModel> => {
      const worker = inWorker?.[index];
      if (worker) return { model: worker.model, worker };
      const loaded = await loadOnMainThread(source);
      return { model: loaded, loaded };
    };
    const settled = await Promise.allSettled(
      sources.map((source, index) => untilAborted(open(source, index), signal, release)),
    );
    const opened = settled.flatMap((result) => (result.status === 'fulfilled' ? [result.value] : []));
    try {
      const failed = settled.find((result) => result.status === 'rejected');
      if (failed) throw failed.reason;
      checkAborted();
      if (!options.audioContext && typeof AudioContext === 'undefined')
        throw new SpeechFaceError('UNSUPPORTED_INPUT', 'this environment has no Web Audio API (AudioContext)');
    } catch (error) {
      await Promise.all(opened.map(release));
      throw error;
    }
    const byKind = { live: opened[0]!, playback: opened[oneModel ? 0 : 1]! };
    const sourceOf = new Map(opened.map((model, index) => [model.model, sources[index]!]));
    const context = options.audioContext ?? new AudioContext({ latencyHint: 'interactive' });
    return new SpeechFace(
      byKind,
      (model) => loadOnMainThread(sourceOf.get(model)!),
      context,
      !options.audioContext,
      valid,
    );
  }

  get state(): SpeechFaceState {
    return this.currentState;
  }

  get latency(): RuntimeLatency {
    const outputSeconds = this.context.outputLatency ?? this.context.baseLatency ?? 0;
    const connection = this.connection;
    if (connection?.mode !== 'live')
      return { algorithmicSeconds: 0, processingSeconds: this.measuredProcessing, outputSeconds, totalSeconds: 0 };
    const algorithmicSeconds = connection.algorithmicSeconds;
    const delay = this.measuredFrameDelay ?? algorithmicSeconds + this.measuredProcessing;
    const totalSeconds = Math.max(0, delay - (connection.displayDelaySeconds ?? 0));
    return { algorithmicSeconds, processingSeconds: this.measuredProcessing, outputSeconds, totalSeconds };
  }

  /** Resumes the AudioContext; call it from a user gesture (click, key) where the autoplay policy suspended it. */
  async resume(): Promise<void> {
    this.assertAlive('resume');
    await this.context.resume();
  }

  /**
   * Connects a source (replacing the current one). Throws MICROPHONE_PERMISSION_DENIED, NO_INPUT_DEVICE,
   * UNSUPPORTED_INPUT, or AUDIO_CONTEXT_SUSPENDED when the browser keeps audio suspended (then call `resume()`
   * from a user gesture and connect again).
   */
  async connect(source: SpeechSource): Promise<void> {
    this.assertAlive('connect');
    await this.disconnect();
    const generation = ++this.connectGeneration;
    await this.ensureRunning();
    if (generation !== this.connectGeneration) return; // a later connect/disconnect/dispose won
    // The source's kind picks its model, and so the timeline and output frame of that model's FAPs and rate.
    const kind = modelKindOf(source);
    this.currentKind = kind;
    const connection = await openSource(source, this.wiring(generation, kind));
    if (generation !== this.connectGeneration || this.currentState === 'disposed') {
      connection.release(); // a later connect/disconnect/dispose won
      return;
    }
    this.connection = connection;
    this.setState('running');
  }

  /** Stops the current source (one still opening is released when it opens); the face is back at rest. */
  async disconnect(): Promise<void> {
    this.connectGeneration += 1;
    const connection = this.connection;
    this.connection = undefined;
    connection?.release();
    this.timeline.clear();
    this.pendingSpeechEvents = [];
    this.measuredFrameDelay = undefined;
    this.lastEmittedFrameTime = -Infinity;
    this.lastDisplayTime = -Infinity; // a new source may run on another clock (a live source's lags the output)
    this.output.reset(); // the reused output frame: at rest and undriven now, so a viseme shows through
    if (this.currentState === 'running' || this.currentState === 'suspended') this.setState('idle');
  }

  /**
   * Advances by `deltaTime` seconds (your frame's duration) and returns the frame to show now: FAP values at the
   * instant being heard, interpolated between model frames, or easing to rest where none covers it; `driven` marks
   * the FAPs the speech drives (none once at rest). Pass it whole to `face.applyFaps(frame)`. The returned object
   * and its arrays are reused by the next call.
   */
  update(deltaTime: number): DrivenFapFrame {
    if (!Number.isFinite(deltaTime) || deltaTime < 0)
      throw new SpeechFaceError('INVALID_OPTIONS', `update(deltaTime) takes seconds >= 0, got ${deltaTime}`);
    // A context that does not run (suspended by the page or the OS, interrupted) holds its sound: the face rests
    // until the clock moves on. (An OfflineAudioContext, stopped at each step, has moved on between updates.)
    const clock = this.displayTime();
    const stopped = this.context.state !== 'running' && clock <= this.lastDisplayTime;
    // The output clock is extrapolated from the audio thread's last timestamp; on a loaded machine a late one steps
    // it back a few ms. The face holds its instant rather than show an earlier one; a larger step is a new clock.
    const jittered = clock < this.lastDisplayTime && this.lastDisplayTime - clock < MAX_HELD_CLOCK_STEP_SECONDS;
    const time = stopped || jittered ? this.lastDisplayTime : clock;
    this.lastDisplayTime = time;
    const frame = this.output.frame;
    frame.time = time;
    if (this.currentState === 'disposed' || stopped || !this.timeline.sample(time, frame.values))
      this.output.easeToRest(deltaTime);
    else this.output.markModelDriven();
    this.emitDue(time);
    return frame;
  }

  /** Context-clock seconds of the instant the face shows now. */
  displayTime(): number {
    const connection = this.connection;
    if (connection?.mode === 'live') {
      if (connection.displayDelaySeconds !== undefined)
        return outputClock(this.context) - connection.displayDelaySeconds;
      const lag = this.measuredFrameDelay ?? connection.algorithmicSeconds;
      return this.context.currentTime - lag;
    }
    return outputClock(this.context);
  }

  on<K extends keyof SpeechFaceEvents>(event: K, listener: Listener<K>): () => void {
    let set = this.listeners.get(event);
    if (!set) this.listeners.set(event, (set = new Set()));
    set.add(listener as Listener<never>);
    return () => this.off(event, listener);
  }

  off<K extends keyof SpeechFaceEvents>(event: K, listener: Listener<K>): void {
    this.listeners.get(event)?.delete(listener as Listener<never>);
  }

  /**
   * Releases the source (and one still opening), the audio nodes, the model's session and (if it created it) the
   * AudioContext. The state goes straight to 'disposed' (one 'statechange'); calling it again returns the same
   * promise.
   */
  dispose(): Promise<void> {
    this.disposal ??= this.release();
    return this.disposal;
  }

  private async release(): Promise<void> {
    this.context.removeEventListener('statechange', this.onContextStateChange);
    this.setState('disposed');
    await this.disconnect();
    for (const worker of this.workers.values()) worker.terminate();
    const loaded = [...this.mainThreadModels.values()];
    await Promise.all(
      loaded.map((loading) =>
        loading.then(
          (model) => model.dispose(),
          () => undefined,
        ),
      ),
    );
    if (this.ownsContext) await this.context.close().catch(() => undefined);
    this.listeners.clear();
  }

  /**
   * Resolves once the context runs: `resume()`, then its 'statechange' to 'running', waited for up to
   * `resumeTimeoutSeconds` (the browser holds a context suspended until a user gesture; a slow device takes time).
   */
  private async ensureRunning(): Promise<void> {
    const context = this.context;
    if (context.state === 'running') return;
    if (context.state === 'closed')
      throw new SpeechFaceError('INVALID_STATE', 'the AudioContext is closed: pass a live one in options.audioContext');
    let stopWaiting = (): void => undefined;
    const running = new Promise<void>((resolve) => {
      const check = (): void => {
        if (context.state === 'running') resolve();
      };
      context.addEventListener('statechange', check);
      stopWaiting = () => context.removeEventListener('statechange', check);
      context.resume().then(check, () => undefined);
    });
    try {
      await withTimeout(
        running,
        this.resumeTimeoutSeconds,
        () =>
          new SpeechFaceError(
            'AUDIO_CONTEXT_SUSPENDED',
            `the AudioContext stayed "${context.state}" for ${this.resumeTimeoutSeconds} s after resume() ` +
              "(the browser's autoplay policy holds audio until the user interacts)",
          ),
      );
    } finally {
      stopWaiting();
    }
  }

  /**
   * What the source opened by connect number `generation` needs, with the model of its `kind` (and that model's
   * worker); its frames are dropped once another won.
   */
  private wiring(generation: number, kind: ModelKind): SourceWiring {
    const current = (): boolean => generation === this.connectGeneration && this.currentState !== 'disposed';
    const sink = this.sink;
    const model = this.models[kind];
    const worker = this.workers.get(model);
    const analysis =
      worker &&
      ((): Promise<AnalysisWorker | undefined> =>
        Promise.resolve(this.currentState === 'disposed' ? undefined : worker));
    return {
      context: this.context,
      model,
      mainThreadModel: () => this.mainThreadModel(model),
      workletUrl: this.workletUrl,
      liveCapture: this.liveCapture,
      analysis,
      loadTimeoutSeconds: this.loadTimeoutSeconds,
      speech: this.speechOptions,
      sink: {
        addFrames: (frames) => current() && sink.addFrames(frames),
        addSpeechEvents: (events) => current() && sink.addSpeechEvents(events),
        truncateFrom: (time) => current() && sink.truncateFrom(time),
        reportTiming: (processing, delay) => current() && sink.reportTiming(processing, delay),
        reportError: (error) => current() && sink.reportError(error),
        sourceEnded: () => current() && sink.sourceEnded(),
      },
    };
  }

  private readonly sink: FrameSink = {
    addFrames: (frames) => {
      // Every source's frames enter here: clamped once, they are what 'frame' events carry and `update` blends
      // (every range holds 0, so interpolating and easing to rest stay within the limits).
      for (const frame of frames) clampToFapLimits(frame.values);
      this.timeline.add(frames);
      // Live frames are news when they arrive (the face shows them `latency.totalSeconds` later); playback frames
      // are emitted as the sound reaches them, in `update`, or now if it has passed them (analysis fell behind).
      if (this.connection?.mode === 'live') for (const frame of frames) this.emit('frame', frame);
      else for (const frame of frames) if (frame.time <= this.lastEmittedFrameTime) this.emit('frame', frame);
    },
    addSpeechEvents: (events) => {
      if (events.length === 0) return;
      this.pendingSpeechEvents.push(...events);
      this.pendingSpeechEvents.sort((a, b) => a.time - b.time);
    },
    truncateFrom: (time) => {
      this.timeline.truncateFrom(time);
      const ended = this.pendingSpeechEvents.some((event) => event.kind === 'speechstart' && event.time < time);
      this.pendingSpeechEvents = this.pendingSpeechEvents.filter((event) => event.time < time);
      if (ended) this.emit('speechend', { time });
    },
    reportTiming: (processingSeconds, frameDelaySeconds) => {
      this.measuredProcessing += (processingSeconds - this.measuredProcessing) * MOVING_AVERAGE_WEIGHT;
      if (frameDelaySeconds !== undefined)
        // A decaying maximum, not a mean: the live face is shown this far behind the clock, and showing it less far
        // behind than a late frame would skip that frame.
        this.measuredFrameDelay =
          this.measuredFrameDelay === undefined || frameDelaySeconds > this.measuredFrameDelay
            ? frameDelaySeconds
            : this.measuredFrameDelay + (frameDelaySeconds - this.measuredFrameDelay) * DELAY_DECAY_WEIGHT;
    },
    reportError: (error) => {
      const typed = isSpeechFaceError(error)
        ? error
        : new SpeechFaceError('INFERENCE_FAILED', `the runtime failed: ${String(error)}`, { cause: error });
      this.emit('error', typed);
    },
    sourceEnded: () => {
      // A live source that ended (its tracks) has nothing more to give: back to 'idle' before 'sourceend'.
      // disconnect() is synchronous until its end, so the state has changed when the event fires.
      if (this.connection?.mode === 'live') void this.disconnect();
      this.emit('sourceend', {});
    },
  };

  /** Emits speech events and 'frame' events whose time the display has reached. */
  private emitDue(time: number): void {
    while (this.pendingSpeechEvents.length > 0 && this.pendingSpeechEvents[0]!.time <= time) {
      const event = this.pendingSpeechEvents.shift()!;
      this.emit(event.kind, { time: event.time });
    }
    if (!this.listeners.get('frame')?.size || this.connection?.mode === 'live') return;
    for (const frame of this.timeline.framesBetween(this.lastEmittedFrameTime, time)) this.emit('frame', frame);
    this.lastEmittedFrameTime = Math.max(this.lastEmittedFrameTime, time);
  }

  /**
   * Calls each listener of `event`. One that throws does not stop the others or the caller (`update`, `connect`):
   * its exception becomes a LISTENER_FAILED 'error' event, or goes to console.error when it came from an 'error'
   * listener or nobody listens for errors.
   */
  private emit<K extends keyof SpeechFaceEvents>(event: K, payload: SpeechFaceEvents[K]): void {
    const listeners = this.listeners.get(event);
    if (!listeners?.size) return;
    for (const listener of [...listeners]) {
      try {
        (listener as Listener<K>)(payload);
      } catch (error) {
        const failure = new SpeechFaceError('LISTENER_FAILED', `a '${event}' listener threw ${String(error)}`, {
          cause: error,
        });
        if (event === 'error' || !this.listeners.get('error')?.size) console.error(failure);
        else this.emit('error', failure);
      }
    }
  }

  private setState(state: SpeechFaceState): void {
    if (state === this.currentState) return;
    this.currentState = state;
    this.emit('statechange', { state });
  }

  private readonly onContextStateChange = (): void => {
    if (this.currentState === 'disposed') return;
    if (this.context.state !== 'running' && this.connection) this.setState('suspended');
    else if (this.context.state === 'running') this.setState(this.connection ? 'running' : 'idle');
  };

  /** `model` loaded on the main thread, for a source analysed there: loaded at the first call, once. */
  private mainThreadModel(model: ModelInfo): Promise<LoadedModel> {
    if (this.currentState === 'disposed')
      return Promise.reject(new SpeechFaceError('INVALID_STATE', 'the SpeechFace was disposed while connecting'));
    let loading = this.mainThreadModels.get(model);
    if (!loading) this.mainThreadModels.set(model, (loading = this.loadOnMainThread(model)));
    return loading;
  }

  private assertAlive(method: string): void {
    if (this.currentState === 'disposed')
      throw new SpeechFaceError('INVALID_STATE', `${method}() was called on a disposed SpeechFace`);
  }
}

/**
 * Context time (s) of the sample being heard now: getOutputTimestamp (carried forward to this instant while the
 * context runs; a suspended context's sound stands still), else currentTime − outputLatency.
 */
export function outputClock(context: AudioContext): number {
  const stamp = typeof context.getOutputTimestamp === 'function' ? context.getOutputTimestamp() : undefined;
  if (stamp?.contextTime !== undefined && stamp.performanceTime !== undefined && stamp.performanceTime > 0)
    return context.state === 'running'
      ? stamp.contextTime + (performance.now() - stamp.performanceTime) / 1000
      : stamp.contextTime;
  return context.currentTime - (context.outputLatency ?? context.baseLatency ?? 0);
}

function createAborted(): SpeechFaceError {
  return new SpeechFaceError('INVALID_STATE', 'SpeechFace.create() was aborted by its options.signal');
}

/** A model as `create()` opened it: in the analysis worker, or loaded on the main thread. */
interface OpenedModel {
  readonly model: ModelInfo;
  readonly worker?: AnalysisWorker;
  readonly loaded?: LoadedModel;
}

/** Releases what opening a model opened (the worker, shared by the models in it; or its main-thread session). */
async function release(opened: OpenedModel): Promise<void> {
  opened.worker?.terminate();
  await opened.loaded?.dispose();
}

/**
 * `loading`, or INVALID_STATE as soon as `signal` aborts, whatever the download is doing; what arrives after the
 * abort is released.
 */
function untilAborted<T>(
  loading: Promise<T>,
  signal: AbortSignal | undefined,
  release: (value: T) => unknown,
): Promise<T> {
  if (!signal) return loading;
  return new Promise((resolve, reject) => {
    const onAbort = (): void => {
      reject(createAborted());
      loading.then(release, () => undefined);
    };
    if (signal.aborted) return onAbort();
    signal.addEventListener('abort', onAbort, { once: true });
    loading.then(resolve, reject).finally(() => signal.removeEventListener('abort', onAbort));
  });
}

/**
 * One analysis worker with `models` loaded (one AnalysisWorker per model, in order, sharing it), or undefined (the
 * models then load on the main thread) where there is no Worker or it failed to start: a bundler that did not emit
 * its script, a CSP without `worker-src 'self'`, onnxruntime-web's module not found from the Worker; that failure is
 * logged with its fix. Throws the model's own
 * failures (MODEL_LOAD_FAILED, MODEL_INCOMPATIBLE: loading it on the main thread would fail the same way).
 */
async function startAnalysisWorker(
  models: ModelSource[],
  valid: ValidOptions,
  options: SpeechFaceOptions,
): Promise<AnalysisWorker[] | undefined> {
  if (typeof Worker === 'undefined') return undefined;
  try {
    return await AnalysisWorker.startShared(valid.workerUrl, models.map(workerModelSource), {
      wasmPaths: absoluteWasmPaths(options.wasmPaths),
      onnxRuntimeUrl: options.onnxRuntimeUrl && new URL(options.onnxRuntimeUrl, globalThis.location?.href).href,
      timeoutSeconds: valid.loadTimeoutSeconds,
    });
  } catch (error) {
    if (isModelFailure(error)) throw error;
    console.warn(`speechface: features and inference run on the main thread: ${String(error)}`);
    return undefined;
  }
}

/**
 * The model source with its URLs (`sidecarUrl`, `onnxUrl`, every other `…Url`) made absolute against the page: a
 * worker resolves against its own URL. Bytes are copied to the worker as they are.
 */
function workerModelSource(model: ModelSource): WorkerModelSource {
  const base = (globalThis as { location?: Location }).location?.href;
  const absolute = (url: unknown): string => new URL(String(url), base).href;
  if (typeof model === 'string' || model instanceof URL) return { sidecarUrl: absolute(model) };
  if (!('sidecarUrl' in model)) return model;
  const urls = Object.entries(model).filter(([key, value]) => key.endsWith('Url') && value !== undefined);
  return Object.fromEntries(urls.map(([key, value]) => [key, absolute(value)])) as WorkerModelSource;
}

function absoluteWasmPaths(paths: SpeechFaceOptions['wasmPaths']): SpeechFaceOptions['wasmPaths'] {
  const base = (globalThis as { location?: Location }).location?.href;
  const absolute = (url: string): string => new URL(url, base).href;
  if (typeof paths === 'string') return absolute(paths);
  if (typeof paths !== 'object' || paths === null) return undefined;
  return {
    ...(typeof paths.wasm === 'string' ? { wasm: absolute(paths.wasm) } : {}),
    ...(typeof paths.mjs === 'string' ? { mjs: absolute(paths.mjs) } : {}),
  };
}

interface ValidOptions {
  /** The model source of each kind of source (the same one where one model serves both). */
  models: Record<ModelKind, ModelSource>;
  workletUrl: string;
  analysisThread: AnalysisThread;
  liveCapture: LiveCaptureMode;
  /** undefined: the worker bundled with the library. */
  workerUrl: string | undefined;
  restSeconds: number;
  speech: SpeechActivityOptions;
  /** Seconds per loading step (loadModel's timeoutSeconds). */
  loadTimeoutSeconds: number;
  resumeTimeoutSeconds: number;
}

function validateOptions(options: SpeechFaceOptions): ValidOptions {
  const fail = (problem: string): never => {
    throw new SpeechFaceError('INVALID_OPTIONS', problem);
  };
  if (typeof options !== 'object' || options === null) fail('SpeechFace.create(options) takes an object');
  const known = new Set([
    'model',
    'wasmPaths',
    'numThreads',
    'workletUrl',
    'analysisThread',
    'liveCapture',
    'workerUrl',
    'onnxRuntimeUrl',
    'audioContext',
    'speech',
    'restSeconds',
    'loadTimeoutSeconds',
    'resumeTimeoutSeconds',
    'signal',
  ]);
  for (const key of Object.keys(options)) if (!known.has(key)) fail(`unknown option "${key}"`);
  // The shipped models are named literally there (modelChoice.ts), so that the library build and the user's
  // bundler copy their files and serve them from the page's origin (docs/packaging.md).
  const models = resolveModelChoice(options.model);
  if (options.numThreads !== undefined && !(Number.isInteger(options.numThreads) && options.numThreads >= 1))
    fail(`options.numThreads must be an integer >= 1, got ${options.numThreads}`);
  if (
    options.wasmPaths !== undefined &&
    typeof options.wasmPaths !== 'string' &&
    (typeof options.wasmPaths !== 'object' || options.wasmPaths === null)
  )
    fail('options.wasmPaths must be a folder URL string or { wasm, mjs }');
  if (options.audioContext !== undefined && typeof options.audioContext?.createGain !== 'function')
    fail('options.audioContext must be an AudioContext');
  const restSeconds = options.restSeconds ?? 0.08;
  if (!(restSeconds > 0 && restSeconds <= 10)) fail(`options.restSeconds must be in (0, 10] s, got ${restSeconds}`);
  const speech = { ...DEFAULT_SPEECH_ACTIVITY, ...options.speech };
  if (!(speech.endThresholdDb <= speech.startThresholdDb))
    fail('options.speech.endThresholdDb must be <= startThresholdDb');
  if (!(speech.hangoverSeconds >= 0)) fail('options.speech.hangoverSeconds must be >= 0');
  const loadTimeoutSeconds = options.loadTimeoutSeconds ?? DEFAULT_LOAD_TIMEOUT_SECONDS;
  if (typeof loadTimeoutSeconds !== 'number' || !(loadTimeoutSeconds > 0))
    fail(`options.loadTimeoutSeconds must be seconds > 0 (or Infinity), got ${String(loadTimeoutSeconds)}`);
  const resumeTimeoutSeconds = options.resumeTimeoutSeconds ?? DEFAULT_RESUME_TIMEOUT_SECONDS;
  if (typeof resumeTimeoutSeconds !== 'number' || !(resumeTimeoutSeconds > 0))
    fail(`options.resumeTimeoutSeconds must be seconds > 0 (or Infinity), got ${String(resumeTimeoutSeconds)}`);
  if (options.signal !== undefined && typeof options.signal?.aborted !== 'boolean')
    fail('options.signal must be an AbortSignal');
  if (options.onnxRuntimeUrl !== undefined && !URL.canParse(String(options.onnxRuntimeUrl), globalThis.location?.href))
    fail(
      `options.onnxRuntimeUrl must be a URL (onnxruntime-web's ort.wasm.bundle.min.mjs), got ${String(options.onnxRuntimeUrl)}`,
    );
  const workletUrl = String(options.workletUrl ?? captureWorkletUrl);
  const analysisThread = options.analysisThread ?? 'worker';
  if (!ANALYSIS_THREADS.includes(analysisThread))
    fail(
      `options.analysisThread must be ${ANALYSIS_THREADS.map((name) => `"${name}"`).join(' or ')}, got ${String(analysisThread)}`,
    );
  const liveCapture = options.liveCapture ?? 'auto';
  if (!LIVE_CAPTURE_MODES.includes(liveCapture))
    fail(
      `options.liveCapture must be ${LIVE_CAPTURE_MODES.map((name) => `"${name}"`).join(' or ')}, got ${String(liveCapture)}`,
    );
  const workerUrl = options.workerUrl === undefined ? undefined : String(options.workerUrl);
  return {
    models,
    workletUrl,
    analysisThread,
    liveCapture,
    workerUrl,
    restSeconds,
    speech,
    loadTimeoutSeconds,
    resumeTimeoutSeconds,
  };
}
