// The public runtime: `SpeechFace.create(options)` loads a model, `connect(source)` feeds it speech, and the
// caller's render loop calls `update(deltaTime)` for the FAP frame to show now. See docs/api-runtime.md.
import captureWorkletUrl from './audio/captureWorklet.ts?worker&url';
import { BufferPlayback } from './audio/bufferPlayback.ts';
import type { FrameSink } from './audio/frameSink.ts';
import { LiveCapture, liveAlgorithmicSeconds } from './audio/liveCapture.ts';
import { openMicrophone } from './audio/microphone.ts';
import { PushPlayback } from './audio/pushPlayback.ts';
import type { SpeechSource } from './audio/sources.ts';
import { SpeechFaceError, isSpeechFaceError } from './errors.ts';
import { createFapValues, type FapFrame } from './fap/fapFrame.ts';
import type { ModelFrame } from './inference/fapStream.ts';
import { FapTimeline } from './inference/fapTimeline.ts';
import { loadModel, type LoadedModel, type ModelSource } from './inference/loadModel.ts';
import { DEFAULT_SPEECH_ACTIVITY, type SpeechActivityOptions, type SpeechEvent } from './inference/speechActivity.ts';
import { DEFAULT_LOAD_TIMEOUT_SECONDS } from './inference/withTimeout.ts';

export const SPEECH_FACE_STATES = ['loading', 'idle', 'running', 'suspended', 'disposed'] as const;
/**
 * `loading` (inside `create`) → `idle` (no source) ⇄ `running` (a source connected) → `disposed`; `suspended` while
 * the AudioContext is suspended (autoplay policy) with a source connected.
 */
export type SpeechFaceState = (typeof SPEECH_FACE_STATES)[number];

export interface SpeechFaceOptions {
  /** The model: sidecar URL, `{ sidecarUrl, onnxUrl? }`, or `{ sidecar, onnx }`. Default: the shipped default model next to this code (import.meta.url). */
  model?: ModelSource;
  /** onnxruntime-web's wasm files: a folder URL ending in '/' or `{ wasm, mjs }`. Default: next to onnxruntime-web's module. */
  wasmPaths?: string | { wasm?: string; mjs?: string };
  /** Inference threads; default 1, or up to 4 on a crossOriginIsolated page. */
  numThreads?: number;
  /** URL of the capture AudioWorklet module. Default: the one bundled with the library. */
  workletUrl?: string | URL;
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
}

/** Seconds; see docs/api-runtime.md. */
export interface RuntimeLatency {
  /** Look-ahead + resampler delay + worklet framing of the live path; 0 for playback (analysed ahead). */
  algorithmicSeconds: number;
  /** Measured main-thread time from a live chunk's arrival to its frames (moving average). */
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
  /** A playback source (buffer, push queue) played to its end. */
  sourceend: Record<string, never>;
}

type Listener<K extends keyof SpeechFaceEvents> = (event: SpeechFaceEvents[K]) => void;

type Connection =
  | { mode: 'live'; capture: LiveCapture; release: () => void; displayDelaySeconds: number | undefined }
  | { mode: 'playback'; release: () => void };

/** Weight of a new processing-time measurement in its moving average. */
const MOVING_AVERAGE_WEIGHT = 0.1;
/** Per live chunk (~10 ms), how much of the gap to a lower frame delay the display delay gives back. */
const DELAY_DECAY_WEIGHT = 0.01;

export class SpeechFace {
  readonly context: AudioContext;
  readonly model: LoadedModel;
  private currentState: SpeechFaceState = 'loading';
  private connection: Connection | undefined;
  private readonly timeline: FapTimeline;
  private readonly output: FapFrame = { time: 0, values: createFapValues() };
  private readonly restSeconds: number;
  private readonly speechOptions: SpeechActivityOptions;
  private readonly workletUrl: string;
  private readonly ownsContext: boolean;
  private readonly listeners = new Map<keyof SpeechFaceEvents, Set<Listener<never>>>();
  private pendingSpeechEvents: SpeechEvent[] = [];
  private lastEmittedFrameTime = -Infinity;
  private measuredProcessing = 0;
  private measuredFrameDelay: number | undefined;
  private connectGeneration = 0;
  private cachedAlgorithmicSeconds: number | undefined;

  private constructor(model: LoadedModel, context: AudioContext, ownsContext: boolean, options: ValidOptions) {
    this.model = model;
    this.context = context;
    this.ownsContext = ownsContext;
    this.restSeconds = options.restSeconds;
    this.speechOptions = options.speech;
    this.workletUrl = options.workletUrl;
    this.timeline = new FapTimeline(model.sidecar.output.faps, 1 / model.sidecar.output.frameRateHz);
    context.addEventListener('statechange', this.onContextStateChange);
  }

  /** Loads the model and prepares audio. Throws INVALID_OPTIONS, MODEL_LOAD_FAILED or MODEL_INCOMPATIBLE. */
  static async create(options: SpeechFaceOptions = {}): Promise<SpeechFace> {
    const valid = validateOptions(options);
    const model = await loadModel(valid.model, {
      ...(options.wasmPaths !== undefined ? { wasmPaths: options.wasmPaths } : {}),
      ...(options.numThreads !== undefined ? { numThreads: options.numThreads } : {}),
      timeoutSeconds: valid.loadTimeoutSeconds,
    });
    let context = options.audioContext;
    const ownsContext = !context;
    if (!context) {
      if (typeof AudioContext === 'undefined') {
        await model.dispose();
        throw new SpeechFaceError('UNSUPPORTED_INPUT', 'this environment has no Web Audio API (AudioContext)');
      }
      context = new AudioContext({ latencyHint: 'interactive' });
    }
    const speechFace = new SpeechFace(model, context, ownsContext, valid);
    speechFace.setState('idle');
    return speechFace;
  }

  get state(): SpeechFaceState {
    return this.currentState;
  }

  get latency(): RuntimeLatency {
    const outputSeconds = this.context.outputLatency ?? this.context.baseLatency ?? 0;
    const connection = this.connection;
    if (connection?.mode !== 'live')
      return { algorithmicSeconds: 0, processingSeconds: this.measuredProcessing, outputSeconds, totalSeconds: 0 };
    const algorithmicSeconds = this.liveAlgorithmicSeconds();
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
    const connection = await this.open(source);
    if (generation !== this.connectGeneration || this.currentState === 'disposed') {
      connection.release(); // a later connect/disconnect/dispose won
      return;
    }
    this.connection = connection;
    this.setState('running');
  }

  /** Stops the current source; the face eases to rest. */
  async disconnect(): Promise<void> {
    this.connectGeneration += 1;
    const connection = this.connection;
    this.connection = undefined;
    connection?.release();
    this.timeline.clear();
    this.pendingSpeechEvents = [];
    this.measuredFrameDelay = undefined;
    if (this.currentState === 'running' || this.currentState === 'suspended') this.setState('idle');
  }

  /**
   * Advances by `deltaTime` seconds (your frame's duration) and returns the frame to show now: FAP values at the
   * instant being heard, interpolated between model frames, or easing to rest where none covers it. The returned
   * object and its `values` are reused by the next call.
   */
  update(deltaTime: number): FapFrame {
    if (!Number.isFinite(deltaTime) || deltaTime < 0)
      throw new SpeechFaceError('INVALID_OPTIONS', `update(deltaTime) takes seconds >= 0, got ${deltaTime}`);
    const time = this.displayTime();
    this.output.time = time;
    const values = this.output.values;
    if (this.currentState === 'disposed' || !this.timeline.sample(time, values)) {
      const keep = Math.exp(-deltaTime / this.restSeconds);
      for (const fap of this.model.sidecar.output.faps) values[fap] = values[fap]! * keep;
    }
    this.emitDue(time);
    return this.output;
  }

  /** Context-clock seconds of the instant the face shows now. */
  displayTime(): number {
    const connection = this.connection;
    if (connection?.mode === 'live') {
      if (connection.displayDelaySeconds !== undefined)
        return outputClock(this.context) - connection.displayDelaySeconds;
      const lag = this.measuredFrameDelay ?? this.liveAlgorithmicSeconds();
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

  /** Releases the source, the audio nodes, the model's session and (if it created it) the AudioContext. */
  async dispose(): Promise<void> {
    if (this.currentState === 'disposed') return;
    this.currentState = 'loading'; // quietly: the next state reported is 'disposed', not 'idle'
    await this.disconnect();
    this.context.removeEventListener('statechange', this.onContextStateChange);
    this.setState('disposed');
    await this.model.dispose();
    if (this.ownsContext) await this.context.close().catch(() => undefined);
    this.listeners.clear();
  }

  private async ensureRunning(): Promise<void> {
    if (this.context.state === 'running') return;
    await Promise.race([
      this.context.resume().catch(() => undefined),
      new Promise((resolve) => setTimeout(resolve, 300)),
    ]);
    if ((this.context.state as AudioContextState) !== 'running')
      throw new SpeechFaceError(
        'AUDIO_CONTEXT_SUSPENDED',
        `the AudioContext is "${this.context.state}" (the browser's autoplay policy holds audio until the user interacts)`,
      );
  }

  private async open(source: SpeechSource): Promise<Connection> {
    const context = this.context;
    const sink = this.sink;
    const workletUrl = this.workletUrl;
    switch (source.kind) {
      case 'microphone': {
        const stream = await openMicrophone(source.options);
        try {
          const input = context.createMediaStreamSource(stream);
          const capture = await LiveCapture.start(context, input, this.model, workletUrl, sink, this.speechOptions);
          return {
            mode: 'live',
            capture,
            displayDelaySeconds: undefined,
            release: () => {
              capture.stop();
              for (const track of stream.getTracks()) track.stop();
            },
          };
        } catch (error) {
          for (const track of stream.getTracks()) track.stop();
          throw error;
        }
      }
      case 'media-stream': {
        const input = context.createMediaStreamSource(source.stream);
        const capture = await LiveCapture.start(context, input, this.model, workletUrl, sink, this.speechOptions);
        return { mode: 'live', capture, displayDelaySeconds: undefined, release: () => capture.stop() };
      }
      case 'media-element': {
        const input = mediaElementNode(context, source.element);
        const capture = await LiveCapture.start(context, input, this.model, workletUrl, sink, this.speechOptions);
        // Delay what is heard by the live path's latency (plus a processing budget) so the face keeps up with it.
        const delaySeconds = source.syncDelay ? this.liveAlgorithmicSeconds() + 0.05 : undefined;
        const delay = context.createDelay(Math.max(1, (delaySeconds ?? 0) + 0.1));
        delay.delayTime.value = delaySeconds ?? 0;
        input.connect(delay).connect(context.destination);
        return {
          mode: 'live',
          capture,
          displayDelaySeconds: delaySeconds,
          release: () => {
            capture.stop();
            input.disconnect(delay);
            delay.disconnect();
            input.connect(context.destination); // the element stays audible after disconnect
          },
        };
      }
      case 'buffer': {
        const playback = await BufferPlayback.start(context, source, this.model, sink, this.speechOptions);
        return { mode: 'playback', release: () => playback.stop() };
      }
      case 'push': {
        const playback = new PushPlayback(context, this.model, sink, this.speechOptions);
        source.bind(playback);
        return {
          mode: 'playback',
          release: () => {
            playback.interrupt();
            source.bind(undefined);
          },
        };
      }
      default:
        throw new SpeechFaceError(
          'UNSUPPORTED_INPUT',
          `unknown source ${JSON.stringify((source as { kind?: unknown }).kind)}`,
        );
    }
  }

  private readonly sink: FrameSink = {
    addFrames: (frames) => {
      this.timeline.add(frames);
      // Live frames are news when they arrive (the face shows them `latency.totalSeconds` later); playback frames
      // are emitted as the sound reaches them, in `update`.
      if (this.connection?.mode === 'live') for (const frame of frames) this.emit('frame', frame);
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
    sourceEnded: () => this.emit('sourceend', {}),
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

  private emit<K extends keyof SpeechFaceEvents>(event: K, payload: SpeechFaceEvents[K]): void {
    for (const listener of this.listeners.get(event) ?? []) (listener as Listener<K>)(payload);
  }

  private setState(state: SpeechFaceState): void {
    if (state === this.currentState) return;
    this.currentState = state;
    this.emit('statechange', { state });
  }

  private readonly onContextStateChange = (): void => {
    if (this.currentState === 'disposed' || this.currentState === 'loading') return;
    if (this.context.state !== 'running' && this.connection) this.setState('suspended');
    else if (this.context.state === 'running') this.setState(this.connection ? 'running' : 'idle');
  };

  /** The live path's algorithmic latency, s; computed once (it designs the resampler's filter). */
  private liveAlgorithmicSeconds(): number {
    this.cachedAlgorithmicSeconds ??= liveAlgorithmicSeconds(this.model, this.context.sampleRate);
    return this.cachedAlgorithmicSeconds;
  }

  private assertAlive(method: string): void {
    if (this.currentState === 'disposed')
      throw new SpeechFaceError('INVALID_STATE', `${method}() was called on a disposed SpeechFace`);
  }
}

/** Context time (s) of the sample being heard now: getOutputTimestamp, else currentTime − outputLatency. */
export function outputClock(context: AudioContext): number {
  const stamp = typeof context.getOutputTimestamp === 'function' ? context.getOutputTimestamp() : undefined;
  if (stamp?.contextTime !== undefined && stamp.performanceTime !== undefined && stamp.performanceTime > 0)
    return stamp.contextTime + (performance.now() - stamp.performanceTime) / 1000;
  return context.currentTime - (context.outputLatency ?? context.baseLatency ?? 0);
}

const elementNodes = new WeakMap<HTMLMediaElement, { context: AudioContext; node: MediaElementAudioSourceNode }>();

/** A media element can feed one MediaElementAudioSourceNode ever: reuse it across connects. */
function mediaElementNode(context: AudioContext, element: HTMLMediaElement): MediaElementAudioSourceNode {
  const known = elementNodes.get(element);
  if (known && known.context === context) {
    known.node.disconnect();
    return known.node;
  }
  if (known)
    throw new SpeechFaceError('UNSUPPORTED_INPUT', 'this media element is already bound to another AudioContext');
  const node = context.createMediaElementSource(element);
  elementNodes.set(element, { context, node });
  return node;
}

interface ValidOptions {
  model: ModelSource;
  workletUrl: string;
  restSeconds: number;
  speech: SpeechActivityOptions;
  /** Seconds per loading step (loadModel's timeoutSeconds). */
  loadTimeoutSeconds: number;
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
    'audioContext',
    'speech',
    'restSeconds',
    'loadTimeoutSeconds',
  ]);
  for (const key of Object.keys(options)) if (!known.has(key)) fail(`unknown option "${key}"`);
  let model = options.model;
  if (model === undefined) {
    // The shipped default model, named literally so that the library build and the user's bundler copy both files
    // and serve them from the page's origin (docs/packaging.md).
    model = {
      sidecarUrl: new URL('../public/models/default.json', import.meta.url).href,
      onnxUrl: new URL('../public/models/default.onnx', import.meta.url).href,
    };
  } else if (typeof model !== 'string' && !(model instanceof URL) && (typeof model !== 'object' || model === null))
    fail('options.model must be a URL or { sidecar, onnx }');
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
  const workletUrl = String(options.workletUrl ?? captureWorkletUrl);
  return { model: model as ModelSource, workletUrl, restSeconds, speech, loadTimeoutSeconds };
}
