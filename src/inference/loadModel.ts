// Loading a model: its sidecar (from a URL, a parsed object or JSON text) and its ONNX bytes (from the sidecar's
// `modelFile` next to it, or an ArrayBuffer), checked against each other before any audio is analysed.
import { SpeechFaceError } from '../errors.ts';
import { createDecoder, type Decoder } from './decode.ts';
import { readFeatureTiming } from './readFeatureTiming.ts';
import { windowFrameCount, type WindowTiming } from './windowTiming.ts';
import type * as Ort from 'onnxruntime-web/wasm';
import { applyOnnxRuntimeOptions, type OnnxRuntimeModule, type OnnxRuntimeOptions } from './onnxRuntimeModule.ts';
import {
  describeOrtRuntimeLocation,
  ORT_RUNTIME_FIX,
  ortRuntimeUrls,
  probeOrtRuntimeFiles,
} from './onnxRuntimeFiles.ts';
import { checkSidecarSize, checkSidecarTextSize, parseSidecar, type ModelSidecar } from './sidecar.ts';
import { parseSmoothing, type MovingAverage } from './smoothingConfig.ts';
import { modelFeatureConfig } from './modelFeatureConfig.ts';
import { DEFAULT_LOAD_TIMEOUT_SECONDS, withTimeout } from './withTimeout.ts';

export type ModelSource =
  /** URL of the sidecar `NAME.json`; the ONNX file is fetched from its `modelFile`, relative to it. */
  | string
  | URL
  | {
      /** URL of the sidecar `NAME.json`. */
      sidecarUrl: string | URL;
      /**
       * URL of the ONNX file, when it is not the sidecar's `modelFile` next to it: a bundler that renames files
       * (`default-3f2a.onnx`) needs both URLs, see docs/packaging.md.
       */
      onnxUrl?: string | URL;
      /**
       * URL of the sequence model (the sidecar's `sequence.modelFile`), when it is not next to the sidecar. With
       * `onnxUrl` and without this, the batch model alone is used (same frames, more inference per frame).
       */
      sequenceOnnxUrl?: string | URL;
      /**
       * URL of the streaming model (the sidecar's `streaming.modelFile`), when it is not next to the sidecar; it is
       * used instead of the sequence model. With `onnxUrl` and without this, the sequence model (or the batch one) is.
       */
      streamingOnnxUrl?: string | URL;
    }
  | {
      /** The sidecar: parsed JSON, or its text. */
      sidecar: unknown;
      /** The ONNX model bytes. */
      onnx: ArrayBuffer | Uint8Array;
      /** The sequence model's bytes (the sidecar's `sequence.modelFile`), used instead of `onnx` when given. */
      sequenceOnnx?: ArrayBuffer | Uint8Array;
      /** The streaming model's bytes (the sidecar's `streaming.modelFile`), used instead of the others when given. */
      streamingOnnx?: ArrayBuffer | Uint8Array;
      /** A name for the model in error messages, e.g. its path. */
      label?: string;
    };

export interface LoadedModel {
  readonly sidecar: ModelSidecar;
  readonly timing: WindowTiming;
  readonly decoder: Decoder;
  readonly smoothing: MovingAverage;
  /**
   * Runs the model on `[batch, windowFrames, featureDimension]` normalised windows; returns `[batch, outputDimension]`.
   * Throws INFERENCE_FAILED if onnxruntime fails or any output is not finite (never NaN on a face).
   */
  run(windows: Float32Array, batch: number): Promise<Float32Array>;
  /**
   * Feature frames between consecutive outputs of `runSequence`, when the sequence model (docs/contract.md,
   * "Sequence model") is loaded; undefined when only the batch model is.
   */
  readonly sequenceFramesPerOutput?: number;
  /**
   * Runs the sequence model on `frames` `[frameCount, featureDimension]` normalised feature frames, frameCount =
   * windowFrames + sequenceFramesPerOutput·(P − 1); returns `[P, outputDimension]`, row p equal (to float rounding)
   * to `run` on frames `[p·sequenceFramesPerOutput, p·sequenceFramesPerOutput + windowFrames)`. Each layer is
   * computed once per frame, not once per window. Present exactly when `sequenceFramesPerOutput` is.
   *
   * With the streaming model loaded (docs/contract.md, "Streaming model") and a `carry` whose `state` the call before
   * left, only the last `sequenceFramesPerOutput·P` frames are computed: the frames must then continue that call's
   * (its last window + sequenceFramesPerOutput = this one's first). Set `carry.state` to undefined where a run does
   * not continue; the call then computes the whole run and leaves the state in `carry`.
   */
  runSequence?(frames: Float32Array, frameCount: number, carry?: SequenceCarry): Promise<Float32Array>;
  dispose(): Promise<void>;
}

/** A stream's convolution state between calls of the streaming model; opaque, owned by the stream. */
export interface SequenceCarry {
  state: unknown;
}

/**
 * What the main thread needs of a model that runs elsewhere (the analysis Worker): its sidecar and its timing, as the
 * Worker loaded and checked them. A LoadedModel is one.
 */
export type ModelInfo = Pick<LoadedModel, 'sidecar' | 'timing'>;

export interface LoadModelOptions extends OnnxRuntimeOptions {
  /** The fetch to use (tests, custom headers); default the global fetch. */
  fetch?: typeof fetch;
  /**
   * Seconds (> 0, or Infinity) that each step may take: fetching the sidecar, fetching the ONNX file, probing and
   * initialising onnxruntime-web's wasm runtime, opening the session. A step that takes longer fails with
   * MODEL_LOAD_FAILED naming its URL. Default 30 s.
   */
  timeoutSeconds?: number;
}

/**
 * A test seam, not part of the public `loadModel` (src/index.ts types it without): accept a feature configuration
 * this runtime cannot compute, for tests that bring their own feature code (`AnalyzeOptions.features`).
 */
export interface ModelLoadingSeams extends LoadModelOptions {
  skipFeatureCheck?: boolean;
  /** Load the batch model even when the sidecar names a sequence model (parity tests, benchmarks). */
  batchModelOnly?: boolean;
  /** Load the sequence model even when the sidecar names a streaming model (parity tests, benchmarks). */
  noStreamingModel?: boolean;
  /**
   * The onnxruntime-web module to run it with (the analysis Worker's, imported at run time); default
   * `import('onnxruntime-web/wasm')`, the same module the main thread imports.
   */
  onnxRuntime?: OnnxRuntimeModule;
}

/** Set once a session opened: onnxruntime-web's wasm runtime is initialised for this page and is not probed again. */
let runtimeReady = false;

export async function loadModel(source: ModelSource, options: ModelLoadingSeams = {}): Promise<LoadedModel> {
  const timeoutSeconds = options.timeoutSeconds ?? DEFAULT_LOAD_TIMEOUT_SECONDS;
  if (!(timeoutSeconds > 0))
    throw new SpeechFaceError('INVALID_OPTIONS', `timeoutSeconds must be > 0 s (or Infinity), got ${timeoutSeconds}`);
  const fetchFunction = options.fetch ?? globalThis.fetch;
  const read = await readModelSource(source, fetchFunction, timeoutSeconds, {
    batchModelOnly: options.batchModelOnly === true,
    noStreamingModel: options.noStreamingModel === true,
  });
  const { sidecarJson, label, onnxBytes, onnxLabel, kind } = read;
  const sidecar = parseSidecar(sidecarJson, label);
  // The sequence or streaming model replaces the batch one: it runs single windows too (all the frames of a window).
  const framesPerOutput = kind === 'batch' ? undefined : sidecar[kind]!.framesPerOutput;
  const timing = { ...readFeatureTiming(sidecar.features, label), ...windowContext(sidecar) };
  const smoothing = parseSmoothing(sidecar.smoothing);
  const decoder = createDecoder(sidecar.decode, sidecar.output.faps, sidecar.patterns);
  if (!options.skipFeatureCheck) modelFeatureConfig(sidecar, label);

  const ort = options.onnxRuntime ?? (await import('onnxruntime-web/wasm'));
  applyOnnxRuntimeOptions(ort, options);
  const session = await openSession(ort, onnxBytes, onnxLabel, fetchFunction, timeoutSeconds);
  const mismatch = sessionMismatch(session, sidecar, windowFrameCount(timing), decoder.outputDimension, kind);
  if (mismatch) {
    await session.release();
    throw new SpeechFaceError('MODEL_INCOMPATIBLE', `the ONNX model ${onnxLabel} ${mismatch} (sidecar ${label})`);
  }
  const windowFrames = windowFrameCount(timing);
  const windowSize = windowFrames * sidecar.featureDimension;
  const outputDimension = decoder.outputDimension;
  const stateSize = sidecar.streaming ? sidecar.streaming.stateShape[0] * sidecar.streaming.stateShape[1] : 0;
  let released = false;

  /**
   * `[batch, frames, D]` in → the last `outputs` of each batch row's `[batch, outputs', K]` out, `[batch · outputs,
   * K]` (outputs' = outputs but for the streaming model's priming call); with the streaming model, `state` in and
   * the next state left in `carry`.
   */
  async function infer(
    values: Float32Array,
    batch: number,
    frames: number,
    outputs: number,
    carry?: SequenceCarry,
  ): Promise<Float32Array> {
    if (released) throw new SpeechFaceError('INVALID_STATE', `${label} was disposed; it cannot run`);
    let data: Float32Array;
    try {
      const shape =
        kind === 'batch' ? [batch, windowFrames, sidecar.featureDimension] : [batch, frames, sidecar.featureDimension];
      const input = new ort.Tensor('float32', values, shape);
      const feeds: Record<string, Ort.Tensor> = { [sidecar.input.name]: input };
      const carried = carry?.state as Ort.Tensor | undefined;
      if (kind === 'streaming')
        feeds[STREAMING_STATE_INPUT] =
          carried ??
          new ort.Tensor('float32', new Float32Array(batch * stateSize), [batch, ...sidecar.streaming!.stateShape]);
      const results = await session.run(feeds);
      const output = results[sidecar.output.name];
      if (!output) throw new Error(`no output "${sidecar.output.name}"`);
      data = output.data as Float32Array;
      const perRow = data.length / (batch * outputDimension); // outputs of each batch row
      if (!Number.isInteger(perRow) || perRow < outputs)
        throw new Error(`output has ${data.length} values, expected ${batch} × ≥ ${outputs} × ${outputDimension}`);
      // More only from the streaming model's priming call (batch 1): its first outputs read the zero state.
      if (perRow > outputs) data = data.subarray((perRow - outputs) * outputDimension);
      input.dispose();
      carried?.dispose();
      const nextState = results[STREAMING_STATE_OUTPUT];
      if (carry && nextState) carry.state = nextState;
      for (const tensor of Object.values(results)) if (tensor !== output && tensor !== carry?.state) tensor.dispose();
    } catch (error) {
      throw new SpeechFaceError('INFERENCE_FAILED', `${label}: onnxruntime-web failed to run: ${String(error)}`, {
        cause: error,
      });
    }
    for (let i = 0; i < data.length; i += 1)
      if (!Number.isFinite(data[i]!))
        throw new SpeechFaceError('INFERENCE_FAILED', `${label}: the model produced a non-finite output (${data[i]})`);
    return data;
  }

  return {
    sidecar,
    timing,
    decoder,
    smoothing,
    ...(framesPerOutput
      ? {
          sequenceFramesPerOutput: framesPerOutput,
          async runSequence(frames: Float32Array, frameCount: number, carry?: SequenceCarry) {
            const outputs = (frameCount - windowFrames) / framesPerOutput + 1;
            if (!Number.isInteger(outputs) || outputs < 1 || frames.length !== frameCount * sidecar.featureDimension)
              throw new RangeError(
                `frames has ${frames.length} values for ${frameCount} frames; expected ${windowFrames} + ` +
                  `${framesPerOutput}·(outputs − 1) frames × ${sidecar.featureDimension}`,
              );
            if (kind !== 'streaming' || carry?.state === undefined) return infer(frames, 1, frameCount, outputs, carry);
            // Continuing: the state holds the trunk over every earlier frame; only the new ones are computed.
            const newFrames = framesPerOutput * outputs;
            const tail = frames.subarray((frameCount - newFrames) * sidecar.featureDimension, frames.length);
            return infer(tail, 1, newFrames, outputs, carry);
          },
        }
      : {}),
    async run(windows, batch) {
      if (released) throw new SpeechFaceError('INVALID_STATE', `${label} was disposed; it cannot run`);
      if (windows.length !== batch * windowSize)
        throw new RangeError(`windows has ${windows.length} values; expected batch ${batch} × ${windowSize}`);
      if (batch === 0) return new Float32Array(0);
      if (kind !== 'streaming') return infer(windows, batch, windowFrames, 1);
      // The streaming model runs batch 1 (docs/contract.md): one call per window, each from a zero state.
      const outputs = new Float32Array(batch * outputDimension);
      for (let row = 0; row < batch; row += 1)
        outputs.set(
          await infer(windows.subarray(row * windowSize, (row + 1) * windowSize), 1, windowFrames, 1),
          row * outputDimension,
        );
      return outputs;
    },
    async dispose() {
      if (released) return;
      released = true;
      await session.release();
    },
  };
}

/** The streaming model's state, in and out (docs/contract.md, "Streaming model"). */
const STREAMING_STATE_INPUT = 'state';
const STREAMING_STATE_OUTPUT = 'next_state';

/**
 * Opens the ONNX session. Before onnxruntime-web's first initialisation its runtime files (from `wasmPaths`) are
 * probed, so that a missing one is named; the whole step is bounded by `timeoutSeconds`, because a runtime file that
 * never arrives leaves onnxruntime-web's own promise pending for ever.
 */
async function openSession(
  ort: OnnxRuntimeModule,
  onnxBytes: Uint8Array,
  onnxLabel: string,
  fetchFunction: typeof fetch,
  timeoutSeconds: number,
): Promise<Ort.InferenceSession> {
  const pageUrl = (globalThis as { location?: Location }).location?.href;
  const wasmPaths: unknown = ort.env.wasm.wasmPaths;
  if (!runtimeReady) await probeOrtRuntimeFiles(ortRuntimeUrls(wasmPaths, pageUrl), fetchFunction, timeoutSeconds);
  const initialising = !runtimeReady;
  let session: Ort.InferenceSession;
  try {
    session = await withTimeout(
      ort.InferenceSession.create(onnxBytes, { executionProviders: ['wasm'], graphOptimizationLevel: 'all' }),
      timeoutSeconds,
      () =>
        new SpeechFaceError(
          'MODEL_LOAD_FAILED',
          initialising
            ? `onnxruntime-web did not initialise within ${timeoutSeconds} s (its runtime from ` +
                `${describeOrtRuntimeLocation(wasmPaths, pageUrl)} never arrived); ${ORT_RUNTIME_FIX}`
            : `onnxruntime-web did not open the ONNX model ${onnxLabel} within ${timeoutSeconds} s`,
        ),
    );
  } catch (error) {
    if (error instanceof SpeechFaceError) throw error;
    // "no available backend found": the wasm runtime itself failed to load (a missing or non-wasm file), not the model.
    const runtimeFailed =
      /no available backend|initializeWebAssembly|initWasm|fetching of the wasm|dynamically imported/i.test(
        String(error),
      );
    throw new SpeechFaceError(
      'MODEL_LOAD_FAILED',
      runtimeFailed
        ? `onnxruntime-web could not load its wasm runtime from ${describeOrtRuntimeLocation(wasmPaths, pageUrl)} ` +
            `(${String(error)}); ${ORT_RUNTIME_FIX}`
        : `onnxruntime-web could not open the ONNX model ${onnxLabel} (truncated, or not an ONNX file?): ${String(error)}`,
      { cause: error },
    );
  }
  runtimeReady = true;
  return session;
}

/**
 * What in the session's inputs and outputs contradicts the sidecar (names, then the fixed dimensions of
 * `[batch, windowFrames, featureDimension]` in and `[batch, outputDimension]` out), or undefined: another model's
 * network under this sidecar fails here, at load, not as INFERENCE_FAILED at its first frame.
 */
function sessionMismatch(
  session: Ort.InferenceSession,
  sidecar: ModelSidecar,
  windowFrames: number,
  outputDimension: number,
  kind: RunModelKind,
): string | undefined {
  const { input, output } = sidecar;
  const inputs = kind === 'streaming' ? [input.name, STREAMING_STATE_INPUT] : [input.name];
  const outputs = kind === 'streaming' ? [output.name, STREAMING_STATE_OUTPUT] : [output.name];
  if (
    inputs.some((name) => !session.inputNames.includes(name)) ||
    outputs.some((name) => !session.outputNames.includes(name))
  )
    return (
      `has inputs ${JSON.stringify(session.inputNames)} and outputs ${JSON.stringify(session.outputNames)}; ` +
      `the sidecar's ${kind} model has ${JSON.stringify(inputs)} and ${JSON.stringify(outputs)}`
    );
  const dimension = sidecar.featureDimension;
  const shapes: Record<RunModelKind, [(number | string)[], (number | string)[]]> = {
    batch: [
      ['batch', windowFrames, dimension],
      ['batch', outputDimension],
    ],
    sequence: [
      ['batch', 'frames', dimension],
      ['batch', 'outputs', outputDimension],
    ],
    streaming: [
      [1, 'frames', dimension],
      [1, 'outputs', outputDimension],
    ],
  };
  const expected: [string, readonly Ort.InferenceSession.ValueMetadata[] | undefined, (number | string)[]][] = [
    [input.name, session.inputMetadata, shapes[kind][0]],
    [output.name, session.outputMetadata, shapes[kind][1]],
  ];
  if (kind === 'streaming') {
    const state = [1, ...sidecar.streaming!.stateShape];
    expected.push(
      [STREAMING_STATE_INPUT, session.inputMetadata, state],
      [STREAMING_STATE_OUTPUT, session.outputMetadata, state],
    );
  }
  for (const [name, metadata, shape] of expected) {
    const value = metadata?.find((item) => item.name === name);
    if (!value?.isTensor || value.shape.length === 0) continue; // onnxruntime-web could not say
    const differs =
      value.shape.length !== shape.length ||
      shape.some(
        (size, axis) => typeof size === 'number' && typeof value.shape[axis] === 'number' && value.shape[axis] !== size,
      );
    if (differs)
      return (
        `has "${name}" of shape ${JSON.stringify(value.shape)}, the sidecar's model ${JSON.stringify(shape)}: ` +
        'it is the network of another model'
      );
  }
  return undefined;
}

function windowContext(sidecar: ModelSidecar): Pick<WindowTiming, 'pastFrames' | 'futureFrames' | 'outputFrameRateHz'> {
  return {
    pastFrames: sidecar.context.pastFrames,
    futureFrames: sidecar.context.futureFrames,
    outputFrameRateHz: sidecar.output.frameRateHz,
  };
}

/** Which of a model's networks runs: the batch model, the sequence model or the streaming model. */
type RunModelKind = 'batch' | 'sequence' | 'streaming';

/** Which networks `loadModel` may run besides the batch model. */
interface RunModelChoice {
  batchModelOnly: boolean;
  noStreamingModel: boolean;
}

/** The files of a model: the sidecar and the bytes of the one network that runs (`kind`). */
interface ModelFiles {
  sidecarJson: unknown;
  onnxBytes: Uint8Array;
  label: string;
  onnxLabel: string;
  kind: RunModelKind;
}

/** Where the sequence and streaming models are fetched from: undefined next to the sidecar, null not at all. */
interface RunModelUrls {
  sequence: string | URL | undefined | null;
  streaming: string | URL | undefined | null;
}

async function readModelSource(
  source: ModelSource,
  fetchFunction: typeof fetch,
  timeoutSeconds: number,
  choice: RunModelChoice,
): Promise<ModelFiles> {
  if (typeof source === 'object' && 'sidecarUrl' in source) {
    // A renamed batch model without a network's URL: that file's name is unknown, so it is not used.
    const renamed = source.onnxUrl !== undefined;
    const urls: RunModelUrls = {
      sequence: choice.batchModelOnly || (renamed && !source.sequenceOnnxUrl) ? null : source.sequenceOnnxUrl,
      streaming:
        choice.batchModelOnly || choice.noStreamingModel || (renamed && !source.streamingOnnxUrl)
          ? null
          : source.streamingOnnxUrl,
    };
    return fetchModel(source.sidecarUrl, source.onnxUrl, urls, fetchFunction, timeoutSeconds);
  }
  if (typeof source === 'object' && !(source instanceof URL)) {
    const label = source.label ?? 'the model';
    let sidecarJson = source.sidecar;
    if (typeof sidecarJson === 'string') {
      checkSidecarTextSize(sidecarJson, `${label}'s sidecar`);
      try {
        sidecarJson = JSON.parse(sidecarJson);
      } catch (error) {
        throw new SpeechFaceError('MODEL_LOAD_FAILED', `${label}'s sidecar is not valid JSON: ${String(error)}`);
      }
    }
    const bytes = (value: ArrayBuffer | Uint8Array): Uint8Array =>
      value instanceof Uint8Array ? value : new Uint8Array(value);
    const onnxBytes = bytes(source.onnx);
    if (onnxBytes.length === 0) throw new SpeechFaceError('MODEL_LOAD_FAILED', `${label}'s ONNX bytes are empty`);
    const named = namedRunModels(sidecarJson);
    const given: [Exclude<RunModelKind, 'batch'>, ArrayBuffer | Uint8Array | undefined, boolean][] = [
      ['streaming', source.streamingOnnx, !choice.batchModelOnly && !choice.noStreamingModel],
      ['sequence', source.sequenceOnnx, !choice.batchModelOnly],
    ];
    for (const [kind, value, allowed] of given) {
      if (!value || !allowed || !named[kind]) continue;
      const runBytes = bytes(value);
      if (runBytes.length === 0)
        throw new SpeechFaceError('MODEL_LOAD_FAILED', `${label}'s ${kind} model bytes are empty`);
      return { sidecarJson, onnxBytes: runBytes, label, onnxLabel: `${label}'s ${kind} model bytes`, kind };
    }
    return { sidecarJson, onnxBytes, label, onnxLabel: `${label}'s ONNX bytes`, kind: 'batch' };
  }
  const none = choice.batchModelOnly ? null : undefined;
  const urls: RunModelUrls = { sequence: none, streaming: choice.noStreamingModel ? null : none };
  return fetchModel(source, undefined, urls, fetchFunction, timeoutSeconds);
}

/** The file names the (unparsed) sidecar gives its sequence and streaming models, where it names them. */
function namedRunModels(sidecarJson: unknown): Partial<Record<Exclude<RunModelKind, 'batch'>, string>> {
  const root = (sidecarJson ?? {}) as Partial<Record<'sequence' | 'streaming', { modelFile?: unknown }>>;
  const named: Partial<Record<Exclude<RunModelKind, 'batch'>, string>> = {};
  for (const kind of ['sequence', 'streaming'] as const) {
    const file = typeof root === 'object' ? root[kind]?.modelFile : undefined;
    if (typeof file === 'string') named[kind] = file;
  }
  return named;
}

/**
 * Fetches the sidecar, then the one ONNX file it runs on: its streaming model, else its sequence model, where it
 * names one and its URL in `urls` is not null (by default the sidecar's `modelFile` of that model next to it); else
 * the batch model at `onnxUrl` or, by default, the sidecar's `modelFile` next to it.
 */
async function fetchModel(
  source: string | URL,
  onnxUrl: string | URL | undefined,
  urls: RunModelUrls,
  fetchFunction: typeof fetch,
  timeoutSeconds: number,
): Promise<ModelFiles> {
  const pageUrl = (globalThis as { location?: Location }).location?.href;
  const sidecarUrl = new URL(String(source), pageUrl);
  const label = sidecarUrl.href;
  const sidecarBytes = await fetchBytes(sidecarUrl, fetchFunction, 'sidecar', timeoutSeconds);
  checkSidecarSize(sidecarBytes.byteLength, `the sidecar ${label}`);
  const sidecarText = new TextDecoder().decode(sidecarBytes);
  let sidecarJson: unknown;
  try {
    sidecarJson = JSON.parse(sidecarText);
  } catch (error) {
    // A dev server that answers unknown paths with its index page sends HTML here: say so.
    const html = /^\s*</.test(sidecarText) ? ' (it is HTML: the URL is probably wrong or the file is not served)' : '';
    throw new SpeechFaceError('MODEL_LOAD_FAILED', `the sidecar ${label} is not JSON${html}: ${String(error)}`, {
      cause: error,
    });
  }
  const modelFile = (sidecarJson as { modelFile?: unknown } | null)?.modelFile;
  if (typeof modelFile !== 'string')
    throw new SpeechFaceError(
      'MODEL_INCOMPATIBLE',
      `${label}: "modelFile" must name the ONNX file next to the sidecar`,
    );
  const named = namedRunModels(sidecarJson);
  for (const kind of ['streaming', 'sequence'] as const) {
    const url = urls[kind];
    const file = named[kind];
    if (url === null || file === undefined) continue;
    const location = url === undefined ? new URL(file, sidecarUrl) : new URL(String(url), pageUrl);
    const onnxBytes = await fetchBytes(location, fetchFunction, `${kind} model`, timeoutSeconds);
    return { sidecarJson, label, onnxBytes, onnxLabel: location.href, kind };
  }
  const onnxLocation = onnxUrl === undefined ? new URL(modelFile, sidecarUrl) : new URL(String(onnxUrl), pageUrl);
  const onnxBytes = await fetchBytes(onnxLocation, fetchFunction, 'ONNX model', timeoutSeconds);
  return { sidecarJson, onnxBytes, label, onnxLabel: onnxLocation.href, kind: 'batch' };
}

/** Fetches a file whole; the request and its body together are bounded by `timeoutSeconds`. */
async function fetchBytes(
  url: URL,
  fetchFunction: typeof fetch,
  what: string,
  timeoutSeconds: number,
): Promise<Uint8Array> {
  const controller = new AbortController();
  const onTimeout = (): SpeechFaceError => {
    controller.abort();
    return new SpeechFaceError(
      'MODEL_LOAD_FAILED',
      `fetching the ${what} ${url.href} did not finish within ${timeoutSeconds} s (the server did not answer)`,
    );
  };
  let response: Response;
  try {
    response = await withTimeout(fetchFunction(url, { signal: controller.signal }), timeoutSeconds, onTimeout);
  } catch (error) {
    if (error instanceof SpeechFaceError) throw error;
    throw new SpeechFaceError('MODEL_LOAD_FAILED', `fetching the ${what} ${url.href} failed: ${String(error)}`, {
      cause: error,
    });
  }
  if (!response.ok)
    throw new SpeechFaceError('MODEL_LOAD_FAILED', `fetching the ${what} ${url.href} gave HTTP ${response.status}`);
  try {
    return new Uint8Array(await withTimeout(response.arrayBuffer(), timeoutSeconds, onTimeout));
  } catch (error) {
    if (error instanceof SpeechFaceError) throw error;
    throw new SpeechFaceError('MODEL_LOAD_FAILED', `reading the ${what} ${url.href} failed: ${String(error)}`, {
      cause: error,
    });
  }
}
