// Loading a model: its sidecar (from a URL, a parsed object or JSON text) and its ONNX bytes (from the sidecar's
// `modelFile` next to it, or an ArrayBuffer), checked against each other before any audio is analysed.
import { SpeechFaceError } from '../errors.ts';
import { createDecoder, type Decoder } from './decode.ts';
import { readFeatureTiming } from './readFeatureTiming.ts';
import { type WindowTiming } from './windowTiming.ts';
import { configureOnnxRuntime, ort, type OnnxRuntimeOptions } from './onnxRuntime.ts';
import {
  describeOrtRuntimeLocation,
  ORT_RUNTIME_FIX,
  ortRuntimeUrls,
  probeOrtRuntimeFiles,
} from './onnxRuntimeFiles.ts';
import { parseSidecar, type ModelSidecar } from './sidecar.ts';
import { parseSmoothing, type MovingAverage } from './smoothing.ts';
import { windowFrameCount } from './contextWindows.ts';
import { modelFeatureConfig } from './modelFeatures.ts';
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
    }
  | {
      /** The sidecar: parsed JSON, or its text. */
      sidecar: unknown;
      /** The ONNX model bytes. */
      onnx: ArrayBuffer | Uint8Array;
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
  dispose(): Promise<void>;
}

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
}

/** Set once a session opened: onnxruntime-web's wasm runtime is initialised for this page and is not probed again. */
let runtimeReady = false;

export async function loadModel(source: ModelSource, options: ModelLoadingSeams = {}): Promise<LoadedModel> {
  const timeoutSeconds = options.timeoutSeconds ?? DEFAULT_LOAD_TIMEOUT_SECONDS;
  if (!(timeoutSeconds > 0))
    throw new SpeechFaceError('INVALID_OPTIONS', `timeoutSeconds must be > 0 s (or Infinity), got ${timeoutSeconds}`);
  const fetchFunction = options.fetch ?? globalThis.fetch;
  const { sidecarJson, onnxBytes, label, onnxLabel } = await readModelSource(source, fetchFunction, timeoutSeconds);
  const sidecar = parseSidecar(sidecarJson, label);
  const timing = { ...readFeatureTiming(sidecar.features, label), ...windowContext(sidecar) };
  const smoothing = parseSmoothing(sidecar.smoothing);
  const decoder = createDecoder(sidecar.decode, sidecar.output.faps, sidecar.patterns);
  if (!options.skipFeatureCheck) modelFeatureConfig(sidecar, label);

  configureOnnxRuntime(options);
  const session = await openSession(onnxBytes, onnxLabel, fetchFunction, timeoutSeconds);
  const mismatch = sessionMismatch(session, sidecar, windowFrameCount(timing), decoder.outputDimension);
  if (mismatch) {
    await session.release();
    throw new SpeechFaceError('MODEL_INCOMPATIBLE', `the ONNX model ${onnxLabel} ${mismatch} (sidecar ${label})`);
  }
  const windowSize = windowFrameCount(timing) * sidecar.featureDimension;
  let released = false;

  return {
    sidecar,
    timing,
    decoder,
    smoothing,
    async run(windows, batch) {
      if (released) throw new SpeechFaceError('INVALID_STATE', `${label} was disposed; it cannot run`);
      if (windows.length !== batch * windowSize)
        throw new RangeError(`windows has ${windows.length} values; expected batch ${batch} × ${windowSize}`);
      if (batch === 0) return new Float32Array(0);
      let data: Float32Array;
      try {
        const input = new ort.Tensor('float32', windows, [batch, windowFrameCount(timing), sidecar.featureDimension]);
        const results = await session.run({ [sidecar.input.name]: input });
        const output = results[sidecar.output.name];
        if (!output) throw new Error(`no output "${sidecar.output.name}"`);
        data = output.data as Float32Array;
        const expected = batch * decoder.outputDimension;
        if (data.length !== expected) throw new Error(`output has ${data.length} values, expected ${expected}`);
        input.dispose();
        for (const tensor of Object.values(results)) if (tensor !== output) tensor.dispose();
      } catch (error) {
        throw new SpeechFaceError('INFERENCE_FAILED', `${label}: onnxruntime-web failed to run: ${String(error)}`, {
          cause: error,
        });
      }
      for (let i = 0; i < data.length; i += 1)
        if (!Number.isFinite(data[i]!))
          throw new SpeechFaceError(
            'INFERENCE_FAILED',
            `${label}: the model produced a non-finite output (${data[i]})`,
          );
      return data;
    },
    async dispose() {
      if (released) return;
      released = true;
      await session.release();
    },
  };
}

/**
 * Opens the ONNX session. Before onnxruntime-web's first initialisation its runtime files (from `wasmPaths`) are
 * probed, so that a missing one is named; the whole step is bounded by `timeoutSeconds`, because a runtime file that
 * never arrives leaves onnxruntime-web's own promise pending for ever.
 */
async function openSession(
  onnxBytes: Uint8Array,
  onnxLabel: string,
  fetchFunction: typeof fetch,
  timeoutSeconds: number,
): Promise<ort.InferenceSession> {
  const pageUrl = (globalThis as { location?: Location }).location?.href;
  const wasmPaths: unknown = ort.env.wasm.wasmPaths;
  if (!runtimeReady) await probeOrtRuntimeFiles(ortRuntimeUrls(wasmPaths, pageUrl), fetchFunction, timeoutSeconds);
  const initialising = !runtimeReady;
  let session: ort.InferenceSession;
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
  session: ort.InferenceSession,
  sidecar: ModelSidecar,
  windowFrames: number,
  outputDimension: number,
): string | undefined {
  const { input, output } = sidecar;
  if (!session.inputNames.includes(input.name) || !session.outputNames.includes(output.name))
    return (
      `has inputs ${JSON.stringify(session.inputNames)} and outputs ${JSON.stringify(session.outputNames)}; ` +
      `the sidecar names "${input.name}" and "${output.name}"`
    );
  const expected: [string, readonly ort.InferenceSession.ValueMetadata[] | undefined, (number | string)[]][] = [
    [input.name, session.inputMetadata, ['batch', windowFrames, sidecar.featureDimension]],
    [output.name, session.outputMetadata, ['batch', outputDimension]],
  ];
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

async function readModelSource(
  source: ModelSource,
  fetchFunction: typeof fetch,
  timeoutSeconds: number,
): Promise<{ sidecarJson: unknown; onnxBytes: Uint8Array; label: string; onnxLabel: string }> {
  if (typeof source === 'object' && 'sidecarUrl' in source)
    return fetchModel(source.sidecarUrl, source.onnxUrl, fetchFunction, timeoutSeconds);
  if (typeof source === 'object' && !(source instanceof URL)) {
    const label = source.label ?? 'the model';
    let sidecarJson = source.sidecar;
    if (typeof sidecarJson === 'string') {
      try {
        sidecarJson = JSON.parse(sidecarJson);
      } catch (error) {
        throw new SpeechFaceError('MODEL_LOAD_FAILED', `${label}'s sidecar is not valid JSON: ${String(error)}`);
      }
    }
    const onnxBytes = source.onnx instanceof Uint8Array ? source.onnx : new Uint8Array(source.onnx);
    if (onnxBytes.length === 0) throw new SpeechFaceError('MODEL_LOAD_FAILED', `${label}'s ONNX bytes are empty`);
    return { sidecarJson, onnxBytes, label, onnxLabel: `${label}'s ONNX bytes` };
  }
  return fetchModel(source, undefined, fetchFunction, timeoutSeconds);
}

/** Fetches the sidecar, then the ONNX file at `onnxUrl` or, by default, the sidecar's `modelFile` next to it. */
async function fetchModel(
  source: string | URL,
  onnxUrl: string | URL | undefined,
  fetchFunction: typeof fetch,
  timeoutSeconds: number,
): Promise<{ sidecarJson: unknown; onnxBytes: Uint8Array; label: string; onnxLabel: string }> {
  const pageUrl = (globalThis as { location?: Location }).location?.href;
  const sidecarUrl = new URL(String(source), pageUrl);
  const label = sidecarUrl.href;
  const sidecarText = new TextDecoder().decode(await fetchBytes(sidecarUrl, fetchFunction, 'sidecar', timeoutSeconds));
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
  const onnxLocation = onnxUrl === undefined ? new URL(modelFile, sidecarUrl) : new URL(String(onnxUrl), pageUrl);
  const onnxBytes = await fetchBytes(onnxLocation, fetchFunction, 'ONNX model', timeoutSeconds);
  return { sidecarJson, onnxBytes, label, onnxLabel: onnxLocation.href };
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
