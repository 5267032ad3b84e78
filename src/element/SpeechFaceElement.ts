// `<speech-face>`: a talking face in one tag. It owns a canvas (sized by CSS), a three.js view with the face lights,
// the face (the default head or a glTF avatar), an AudioContext and, from the first `speak`/`listen`/`tts.append`,
// a SpeechFace. It draws only while on screen and releases everything when it leaves the page. See
// docs/api-element.md.
import type { MicrophoneOptions } from '../audio/microphone.ts';
import { SpeechFaceError, isSpeechFaceError } from '../errors.ts';
import type { FapValues } from '../fap/fapFrame.ts';
import { SpeechFace, type SpeechFaceOptions } from '../speechface.ts';
import { bufferSource } from '../sources/bufferSource.ts';
import { microphoneSource } from '../sources/microphoneSource.ts';
import { pushSource, type PushSource } from '../sources/pushSource.ts';
import {
  SPEECH_FACE_ATTRIBUTES,
  labelOf,
  parseExpressionAttribute,
  parseIdleAttribute,
  parseUrlAttribute,
  withRuntimeUrlAttributes,
  type ExpressionSetting,
} from './attributes.ts';
import { createElementAudio, type ElementAudio } from './audioOutput.ts';
import { AvatarDownload } from './avatarDownload.ts';
import type { GltfLoaderPluginFactory } from './avatarGltf.ts';
import { loadElementFace, type ElementFace } from './elementFace.ts';
import { FaceView } from './faceView.ts';
import { FrameLoop } from './frameLoop.ts';
import { PlayTracker } from './playTracker.ts';
import { checkSpeakInput } from './speakInput.ts';
import { createElementTts, type ElementTts } from './ttsQueue.ts';
import { watchReducedMotion, watchSize, watchVisibility } from './visibility.ts';

/**
 * `detached` (not in a page: before it is added, and after it is removed, everything released) → `loading` (the
 * face is being built) → `ready` ⇄ `speaking` (a `speak` or the TTS queue plays) / `listening` (the microphone).
 */
export const SPEECH_FACE_ELEMENT_STATES = ['detached', 'loading', 'ready', 'speaking', 'listening'] as const;
export type SpeechFaceElementState = (typeof SPEECH_FACE_ELEMENT_STATES)[number];

/**
 * What `configure()` takes: SpeechFace's options, less the AudioContext (the element owns one) and the signal, plus
 * the avatar's glTF loader plugins.
 */
export interface SpeechFaceElementOptions extends Omit<SpeechFaceOptions, 'audioContext' | 'signal'> {
  /**
   * Registered on the avatar's GLTFLoader, e.g. `[(parser) => new VRMLoaderPlugin(parser)]` from @pixiv/three-vrm:
   * a VRM it reads (`gltf.userData.vrm`) is then driven through its expression manager (`AvatarBinding.fromVrm`).
   */
  gltfLoaderPlugins?: readonly GltfLoaderPluginFactory[];
}

/** The element's events (all `CustomEvent`s) and their `detail`. */
export interface SpeechFaceElementEventMap {
  speechstart: CustomEvent<{ time: number }>;
  speechend: CustomEvent<{ time: number }>;
  statechange: CustomEvent<{ state: SpeechFaceElementState }>;
  error: CustomEvent<SpeechFaceError>;
}

const STYLE = ':host { display: inline-block; width: 300px; height: 300px; } canvas { display: block; }';

/** In Node (tests, SSR) there is no HTMLElement: the class is defined over a stand-in and never registered. */
const ElementBase: typeof HTMLElement =
  typeof HTMLElement === 'undefined' ? (class {} as unknown as typeof HTMLElement) : HTMLElement;

export class SpeechFaceElement extends ElementBase {
  static readonly observedAttributes: readonly string[] = SPEECH_FACE_ATTRIBUTES;

  /** The TTS queue: `append(samples, sampleRateHz)`, `flush()`, `interrupt()`, `queuedSeconds`. */
  readonly tts: ElementTts;
  private currentState: SpeechFaceElementState = 'detached';
  private options: SpeechFaceElementOptions = {};
  private view: FaceView | undefined;
  private face: ElementFace | undefined;
  private faceGeneration = 0;
  private readonly avatarDownload = new AvatarDownload();
  private loop: FrameLoop | undefined;
  private stopWatching: (() => void)[] = [];
  private reducedMotion = false;
  private speech: SpeechFace | undefined;
  private speechLoading: Promise<SpeechFace> | undefined;
  private runtimeGeneration = 0;
  private audio: ElementAudio | undefined;
  private push: PushSource | undefined;
  private readonly play = new PlayTracker();

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    // A constructed sheet, not a <style>: a strict Content-Security-Policy (style-src 'self') allows it.
    const sheet = new CSSStyleSheet();
    sheet.replaceSync(STYLE);
    root.adoptedStyleSheets = [sheet];
    this.tts = createElementTts(
      () => this.connectPush(),
      () => this.push,
    );
  }

  // Attributes and their properties.

  /** The model's sidecar URL (`model="…/default.json"`); absent: the shipped default model. */
  get model(): string | null {
    return this.getAttribute('model');
  }
  set model(url: string | null) {
    this.setOrRemove('model', url);
  }

  /** A glTF avatar's URL (ARKit-52, VRM or Oculus viseme morph targets); absent: the default MPEG-4 head. */
  get avatar(): string | null {
    return this.getAttribute('avatar');
  }
  set avatar(url: string | null) {
    this.setOrRemove('avatar', url);
  }

  /** An expression and its intensity, e.g. `"joy"` or `"joy 0.6"`; absent: neutral. */
  get expression(): string | null {
    return this.getAttribute('expression');
  }
  set expression(value: string | null) {
    this.setOrRemove('expression', value);
  }

  /** Idle life (blinks, gaze, head drift); on by default, always off when the visitor asks for reduced motion. */
  get idle(): boolean {
    try {
      return parseIdleAttribute(this.getAttribute('idle'));
    } catch {
      return true;
    }
  }
  set idle(on: boolean) {
    this.setAttribute('idle', on ? 'on' : 'off');
  }

  /** Silences the sound; the face still speaks. */
  get muted(): boolean {
    return this.hasAttribute('muted');
  }
  set muted(muted: boolean) {
    this.toggleAttribute('muted', muted);
  }

  /** The accessible name (`aria-label`); default "A talking face". */
  get label(): string {
    return labelOf(this.getAttribute('label'));
  }
  set label(label: string) {
    this.setAttribute('label', label);
  }

  get state(): SpeechFaceElementState {
    return this.currentState;
  }

  /** The SpeechFace once the first `speak`/`listen`/`tts.append` has created it (its `latency`, `model`), else undefined. */
  get runtime(): SpeechFace | undefined {
    return this.speech;
  }

  /** The FAP frame the face shows (`[69]`, FAP units, read-only, reused), or undefined before the face is built. */
  get faps(): Readonly<FapValues> | undefined {
    return this.face?.driver.faps;
  }

  /**
   * Runtime options, e.g. asset URLs on your own paths: `{ model, wasmPaths, workletUrl, workerUrl, onnxRuntimeUrl,
   * numThreads, … }` (the `model`, `wasm-paths`, `worklet-url`, `worker-url` and `onnx-runtime-url` attributes win
   * over these), and the avatar's
   * `gltfLoaderPlugins`. Stops what plays; the next use loads anew; new plugins rebuild the avatar.
   */
  configure(options: SpeechFaceElementOptions): void {
    if (typeof options !== 'object' || options === null)
      throw new SpeechFaceError('INVALID_OPTIONS', 'configure() takes an options object ({ model, wasmPaths, … })');
    if ('audioContext' in options || 'signal' in options)
      throw new SpeechFaceError(
        'INVALID_OPTIONS',
        'configure() takes no audioContext or signal: the element owns both',
      );
    const plugins = options.gltfLoaderPlugins;
    if (plugins !== undefined && !(Array.isArray(plugins) && plugins.every((plugin) => typeof plugin === 'function')))
      throw new SpeechFaceError(
        'INVALID_OPTIONS',
        'configure({ gltfLoaderPlugins }) takes an array of functions (parser) => plugin, e.g. [(parser) => new VRMLoaderPlugin(parser)]',
      );
    const pluginsChanged = plugins !== this.options.gltfLoaderPlugins;
    this.options = { ...options };
    this.resetRuntime();
    if (pluginsChanged && this.currentState !== 'detached' && this.hasAttribute('avatar')) void this.buildFace();
  }

  // Speech.

  /**
   * Plays a recording with its face: a URL, `Blob`, `ArrayBuffer` or `AudioBuffer` (analysed whole first, then
   * played in sync). Resolves when it has played (`true`), or `false` when `stop()`, another `speak`, `listen` or
   * `tts.append` cut it short. Call it from a user gesture the first time (the autoplay policy).
   */
  async speak(audio: AudioBuffer | ArrayBuffer | Blob | string | URL): Promise<boolean> {
    const input = checkSpeakInput(audio);
    const speech = await this.runtimeReady();
    const played = this.play.begin();
    this.push = undefined;
    try {
      await speech.connect(bufferSource(input));
    } catch (error) {
      this.play.settle(false);
      throw error;
    }
    if (this.play.isCurrent(played)) this.setState('speaking');
    const completed = await played;
    if (completed) this.setState('ready');
    return completed;
  }

  /** Drives the face from the microphone (not played back) until `stop()`. Throws MICROPHONE_PERMISSION_DENIED or NO_INPUT_DEVICE. */
  async listen(options: MicrophoneOptions = {}): Promise<void> {
    const speech = await this.runtimeReady();
    this.play.settle(false);
    this.push = undefined;
    await speech.connect(microphoneSource(options));
    this.setState('listening');
  }

  /** Stops what plays or listens; the face eases back to rest. */
  async stop(): Promise<void> {
    this.play.settle(false);
    this.push = undefined;
    await this.speech?.disconnect();
    if (this.currentState === 'speaking' || this.currentState === 'listening') this.setState('ready');
  }

  // Custom element lifecycle.

  connectedCallback(): void {
    if (this.currentState !== 'detached') return; // moved within the page: everything is still there
    if (!this.hasAttribute('role')) this.setAttribute('role', 'img');
    this.setAttribute('aria-label', this.label);
    const canvas = document.createElement('canvas');
    canvas.setAttribute('aria-hidden', 'true'); // the host carries the name; the canvas takes no focus
    canvas.style.width = '100%';
    canvas.style.height = '100%';
    this.shadowRoot!.replaceChildren(canvas);
    this.setState('loading');
    try {
      this.view = new FaceView(canvas);
    } catch (error) {
      this.report(error); // WEBGL_UNAVAILABLE: the face is still built (`faps`), speech still plays; nothing is drawn
    }
    const loop = new FrameLoop(this.tick);
    this.loop = loop;
    const motion = watchReducedMotion((reduced) => {
      this.reducedMotion = reduced;
      void this.buildFace();
    });
    this.reducedMotion = motion.reduced;
    this.stopWatching = [
      motion.stop,
      watchSize(this, (width, height) => this.view?.setSize(width, height, devicePixelRatio)),
      watchVisibility(this, (visible) => loop.setVisible(visible)),
    ];
    loop.start();
    void this.buildFace();
  }

  disconnectedCallback(): void {
    // A move within the page disconnects and connects again at once: release only if it stays out.
    queueMicrotask(() => {
      if (!this.isConnected) this.release();
    });
  }

  attributeChangedCallback(name: string, oldValue: string | null, newValue: string | null): void {
    if (oldValue === newValue) return;
    try {
      if (name === 'label') this.setAttribute('aria-label', labelOf(newValue));
      else if (name === 'muted') this.audio?.setMuted(newValue !== null);
      else if (name === 'expression') this.applyExpression(parseExpressionAttribute(newValue));
      else if (name === 'avatar' || name === 'idle') {
        if (name === 'idle') parseIdleAttribute(newValue);
        if (this.currentState !== 'detached') void this.buildFace();
      } else this.resetRuntime(); // model, wasm-paths, worklet-url, worker-url, onnx-runtime-url
    } catch (error) {
      this.report(error);
    }
  }

  // Inside.

  private readonly tick = (deltaTime: number, render: boolean): void => {
    const frame = this.speech?.update(deltaTime);
    const driver = this.face?.driver;
    if (driver && frame) driver.applyFaps(frame);
    if (!render) return;
    this.face?.update(deltaTime); // the driver, then a VRM's own update
    this.view?.render();
  };

  /** Builds the face the attributes ask for and shows it instead of the current one. */
  private async buildFace(): Promise<void> {
    const generation = ++this.faceGeneration;
    let face: ElementFace;
    try {
      const url = parseUrlAttribute(this.getAttribute('avatar'));
      if (url === undefined) this.avatarDownload.abort();
      // One download per URL: a build started while another downloads the same file waits for those bytes.
      const avatar = url === undefined ? undefined : { url, bytes: await this.avatarDownload.bytes(url) };
      if (generation !== this.faceGeneration) return; // a later build parses them, with the latest plugins
      face = await loadElementFace(avatar, this.idle && !this.reducedMotion, this.options.gltfLoaderPlugins);
    } catch (error) {
      if (generation === this.faceGeneration) {
        this.report(error);
        if (this.currentState === 'loading') this.setState('ready');
      }
      return;
    }
    if (generation !== this.faceGeneration || this.currentState === 'detached') {
      face.dispose();
      return;
    }
    const previous = this.face;
    this.face = face;
    this.view?.show(face);
    previous?.dispose();
    try {
      this.applyExpression(parseExpressionAttribute(this.getAttribute('expression')), 0);
    } catch (error) {
      this.report(error);
    }
    if (this.currentState === 'loading') this.setState('ready');
  }

  private applyExpression(setting: ExpressionSetting | null, fadeSeconds = 0.3): void {
    this.face?.driver.setExpression(setting?.name ?? 'neutral', setting?.intensity ?? 0, fadeSeconds);
  }

  /** The SpeechFace, created on first use with the element's AudioContext. */
  private runtimeReady(): Promise<SpeechFace> {
    if (this.currentState === 'detached')
      return Promise.reject(
        new SpeechFaceError('INVALID_STATE', '<speech-face> is not in a page: add it to the document first'),
      );
    this.speechLoading ??= this.createRuntime().catch((error: unknown) => {
      this.speechLoading = undefined;
      throw error;
    });
    return this.speechLoading;
  }

  private async createRuntime(): Promise<SpeechFace> {
    const generation = this.runtimeGeneration;
    const audio = createElementAudio(this.muted);
    let speech: SpeechFace;
    try {
      speech = await SpeechFace.create({ ...this.runtimeOptions(), audioContext: audio.context });
    } catch (error) {
      await audio.close();
      throw error;
    }
    if (generation !== this.runtimeGeneration) {
      await speech.dispose();
      await audio.close();
      throw new SpeechFaceError('INVALID_STATE', '<speech-face> was removed or given another model while it loaded');
    }
    speech.on('speechstart', (detail) => {
      this.play.speechStarted();
      this.dispatchEvent(new CustomEvent('speechstart', { detail }));
    });
    speech.on('speechend', (detail) => {
      this.play.speechEnded();
      this.dispatchEvent(new CustomEvent('speechend', { detail }));
    });
    speech.on('sourceend', () => {
      this.play.sourceEnded();
      if (this.push) this.setState('ready'); // the TTS queue played out; the next append goes on
      if (this.currentState === 'listening') this.setState('ready'); // the microphone's track ended
    });
    speech.on('error', (error) => this.report(error));
    this.audio = audio;
    this.speech = speech;
    return speech;
  }

  private runtimeOptions(): SpeechFaceOptions {
    const { gltfLoaderPlugins: _plugins, ...options }: SpeechFaceElementOptions = this.options;
    return withRuntimeUrlAttributes(options, (name) => this.getAttribute(name));
  }

  private async connectPush(): Promise<PushSource> {
    const speech = await this.runtimeReady();
    if (this.push && speech.state !== 'idle') {
      this.setState('speaking');
      return this.push;
    }
    this.play.settle(false);
    const push = pushSource();
    this.push = push;
    await speech.connect(push);
    this.setState('speaking');
    return push;
  }

  /** Disposes the SpeechFace and its AudioContext (asynchronously); the next use creates them anew. */
  private resetRuntime(): void {
    this.runtimeGeneration += 1;
    this.play.settle(false);
    const speech = this.speech;
    const audio = this.audio;
    this.speech = undefined;
    this.audio = undefined;
    this.speechLoading = undefined;
    this.push = undefined;
    if (speech || audio) void Promise.resolve(speech?.dispose()).finally(() => audio?.close());
    if (this.currentState === 'speaking' || this.currentState === 'listening') this.setState('ready');
  }

  /** Everything the element holds: loop, observers, runtime, audio, face, renderer. */
  private release(): void {
    if (this.currentState === 'detached') return;
    this.loop?.stop();
    this.loop = undefined;
    for (const stop of this.stopWatching) stop();
    this.stopWatching = [];
    this.resetRuntime();
    this.faceGeneration += 1;
    this.avatarDownload.abort();
    this.face?.dispose();
    this.face = undefined;
    this.view?.dispose();
    this.view = undefined;
    this.shadowRoot!.replaceChildren();
    this.setState('detached');
  }

  private setState(state: SpeechFaceElementState): void {
    if (state === this.currentState) return;
    this.currentState = state;
    this.dispatchEvent(new CustomEvent('statechange', { detail: { state } }));
  }

  /** An 'error' event with the typed error (anything else is wrapped, the original as its cause). */
  private report(error: unknown): void {
    const typed = isSpeechFaceError(error)
      ? error
      : new SpeechFaceError('INVALID_STATE', `<speech-face> failed: ${String(error)}`, { cause: error });
    this.dispatchEvent(new CustomEvent('error', { detail: typed }));
  }

  private setOrRemove(name: string, value: string | null): void {
    if (value === null) this.removeAttribute(name);
    else this.setAttribute(name, value);
  }
}

export interface SpeechFaceElement {
  addEventListener<K extends keyof SpeechFaceElementEventMap>(
    type: K,
    listener: (this: SpeechFaceElement, event: SpeechFaceElementEventMap[K]) => void,
    options?: boolean | AddEventListenerOptions,
  ): void;
  addEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | AddEventListenerOptions,
  ): void;
}
