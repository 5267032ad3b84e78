// The JSON sidecar of a model (docs/contract.md, formatVersion 1): parsed and checked before any inference, so
// a wrong or foreign file fails at load time with a message naming the field, never later as NaN on a face.
// The contract is written once, as training/speechface_training/sidecar.schema.json; this hand validation (no
// schema library in the bundle) is proved to accept exactly what the schema accepts by
// tests/unit/contract/sidecarSchema.test.ts. Every size is checked against its limit before anything is allocated.
import { SpeechFaceError } from '../errors.ts';

export const SIDECAR_FORMAT = 'speechface-model';
export const SIDECAR_FORMAT_VERSION = 1;

export const DECODE_KINDS = ['direct', 'binary_pattern'] as const;
export type DecodeKind = (typeof DECODE_KINDS)[number];

export const NORMALIZATION_KINDS = ['global', 'causal'] as const;
export type NormalizationKind = (typeof NORMALIZATION_KINDS)[number];

/** The maxima of sidecar.schema.json: what a sidecar may make the runtime allocate. */
export const SIDECAR_LIMITS = {
  /** Features per frame (featureNames, normalization.mean/std, input.shape[2]). */
  featureDimension: 512,
  /** context.pastFrames and context.futureFrames, each. */
  contextFrames: 1000,
  /** output.faps and each centroid row: the 66 low-level FAPs 3-68. */
  faps: 66,
  /** decode.bits, hence at most 2^12 = 4096 patterns. */
  bits: 12,
  patterns: 4096,
  /** output.frameRateHz. */
  frameRateHz: 1000,
  lookaheadSeconds: 60,
  /** smoothing.movingAverageFrames. */
  movingAverageFrames: 99,
  /** name, preset, modelFile, featureNames[i], input/output names: characters. */
  nameLength: 1000,
} as const;

/**
 * The largest sidecar file read, bytes (1 MiB; the shipped sidecars are under 40 kB): a larger file is refused
 * before it is parsed, so a wrong URL (a model, a video) is never decoded and parsed whole. The Python validator's
 * `SIDECAR_MAX_BYTES` (training/speechface_training/sidecar.py); docs/contract.md states it.
 */
export const SIDECAR_MAX_BYTES = 1_048_576;

/** Throws MODEL_LOAD_FAILED when a sidecar of `byteLength` bytes is over SIDECAR_MAX_BYTES; `source` names it. */
export function checkSidecarSize(byteLength: number, source: string): void {
  if (byteLength > SIDECAR_MAX_BYTES)
    throw new SpeechFaceError(
      'MODEL_LOAD_FAILED',
      `${source} is ${byteLength} bytes, over the ${SIDECAR_MAX_BYTES} bytes (1 MiB) a sidecar may have: it is not a model sidecar (the URL or path probably names another file)`,
    );
}

/** checkSidecarSize for a sidecar given as text: its UTF-8 size. */
export function checkSidecarTextSize(text: string, source: string): void {
  // A UTF-16 unit is at most 3 UTF-8 bytes: only text that could be over the cap is encoded to measure it.
  if (text.length * 3 > SIDECAR_MAX_BYTES) checkSidecarSize(new TextEncoder().encode(text).byteLength, source);
}

const TOP_LEVEL_FIELDS = [
  'format',
  'formatVersion',
  'name',
  'preset',
  'modelFile',
  'features',
  'featureNames',
  'featureDimension',
  'normalization',
  'context',
  'lookaheadSeconds',
  'input',
  'output',
  'decode',
  'patterns',
  'smoothing',
  'training',
  'metrics',
  'createdBy',
  'sequence',
  'streaming',
] as const;

export type DecodeConfig = { kind: 'direct' } | { kind: 'binary_pattern'; bits: number };

export interface NormalizationConfig {
  kind: NormalizationKind;
  /** Per feature dimension, length featureDimension. */
  mean: Float32Array;
  /** Per feature dimension, length featureDimension, all > 0. */
  std: Float32Array;
}

export interface PatternBook {
  /** FAP numbers of the centroid columns. */
  faps: number[];
  /** [patterns][faps.length], FAP units. */
  centroids: Float32Array[];
}

export interface SmoothingConfig {
  /** 'linear_interpolation' (the paper's interpolation smoothing) or 'none'. */
  kind: string;
  /** `movingAverageFrames` (odd, 1-99) for 'linear_interpolation'; see training/speechface_training/decode.py. */
  parameters: Record<string, unknown>;
}

export interface ModelSidecar {
  name: string;
  preset: string;
  /** Relative to the sidecar's URL. */
  modelFile: string;
  /** The FeatureConfig exactly as training/speechface_training/features/config.py serialises it. */
  features: Record<string, unknown>;
  featureNames: string[];
  featureDimension: number;
  normalization: NormalizationConfig;
  context: { pastFrames: number; futureFrames: number };
  /** Audio needed after an output frame's time, seconds. */
  lookaheadSeconds: number;
  input: { name: string; shape: (string | number)[] };
  output: { name: string; frameRateHz: number; faps: number[]; units: string };
  decode: DecodeConfig;
  patterns?: PatternBook;
  smoothing: SmoothingConfig;
  training: Record<string, unknown>;
  metrics: Record<string, unknown>;
  /**
   * The same network over a run of frames (docs/contract.md, "Sequence model"): `modelFile` maps features
   * `[batch, frames, featureDimension]` to `[batch, outputs, outputDimension]`, output p being the batch model on
   * frames `[p·framesPerOutput, p·framesPerOutput + windowFrames)`.
   */
  sequence?: { modelFile: string; framesPerOutput: number };
  /**
   * The same network carrying its convolutions' state (docs/contract.md, "Streaming model"): `modelFile` maps
   * features `[1, frames, featureDimension]` and state `[1, ...stateShape]` (`[positions, channels]`) to
   * `[1, outputs, outputDimension]` and the next state; a call that continues the last one feeds only the
   * `framesPerOutput` new frames of each window.
   */
  streaming?: { modelFile: string; framesPerOutput: number; stateShape: [number, number] };
}

/** Parses and validates a sidecar; `source` names the file in errors. Throws MODEL_INCOMPATIBLE. */
export function parseSidecar(json: unknown, source = 'the sidecar'): ModelSidecar {
  const fail = (problem: string): never => {
    throw new SpeechFaceError('MODEL_INCOMPATIBLE', `${source}: ${problem}`);
  };
  const root = record(json, 'the top level', fail);
  if (root.format !== SIDECAR_FORMAT) fail(`"format" is ${JSON.stringify(root.format)}, not "${SIDECAR_FORMAT}"`);
  if (root.formatVersion !== SIDECAR_FORMAT_VERSION)
    fail(
      `"formatVersion" is ${JSON.stringify(root.formatVersion)}; this runtime reads version ${SIDECAR_FORMAT_VERSION}`,
    );
  onlyFields(root, TOP_LEVEL_FIELDS, 'the top level', fail);
  const name = string(root.name, 'name', fail);
  const preset = string(root.preset, 'preset', fail);
  const modelFile = string(root.modelFile, 'modelFile', fail);
  const features = record(root.features, 'features', fail);

  const featureDimension = boundedInteger(
    root.featureDimension,
    'featureDimension',
    1,
    SIDECAR_LIMITS.featureDimension,
    fail,
  );
  const featureNames = stringArray(root.featureNames, 'featureNames', SIDECAR_LIMITS.featureDimension, fail);
  if (featureNames.length !== featureDimension)
    fail(`"featureNames" has ${featureNames.length} names but featureDimension is ${featureDimension}`);

  const contextJson = record(root.context, 'context', fail);
  onlyFields(contextJson, ['pastFrames', 'futureFrames'], 'context', fail);
  const context = {
    pastFrames: boundedInteger(contextJson.pastFrames, 'context.pastFrames', 0, SIDECAR_LIMITS.contextFrames, fail),
    futureFrames: boundedInteger(
      contextJson.futureFrames,
      'context.futureFrames',
      0,
      SIDECAR_LIMITS.contextFrames,
      fail,
    ),
  };
  const windowFrames = context.pastFrames + 1 + context.futureFrames;

  const normalizationJson = record(root.normalization, 'normalization', fail);
  onlyFields(normalizationJson, ['kind', 'mean', 'std'], 'normalization', fail);
  const normalization: NormalizationConfig = {
    kind: oneOf(normalizationJson.kind, NORMALIZATION_KINDS, 'normalization.kind', fail),
    mean: finiteVector(normalizationJson.mean, featureDimension, 'normalization.mean', fail),
    std: finiteVector(normalizationJson.std, featureDimension, 'normalization.std', fail),
  };
  if (normalization.std.some((value) => !(value > 0))) fail('"normalization.std" has a value that is not > 0');
  const featureNormalization = features.normalization;
  const featureNormalizationKind =
    typeof featureNormalization === 'object' && featureNormalization !== null
      ? (featureNormalization as Record<string, unknown>).kind
      : undefined;
  if (typeof featureNormalizationKind === 'string' && featureNormalizationKind !== normalization.kind)
    fail(
      `"normalization.kind" is "${normalization.kind}" but "features.normalization.kind" is "${featureNormalizationKind}"`,
    );

  const lookaheadSeconds = nonNegativeNumber(root.lookaheadSeconds, 'lookaheadSeconds', fail);
  if (lookaheadSeconds > SIDECAR_LIMITS.lookaheadSeconds)
    fail(`"lookaheadSeconds" is ${lookaheadSeconds}; at most ${SIDECAR_LIMITS.lookaheadSeconds} s is supported`);

  const inputJson = record(root.input, 'input', fail);
  onlyFields(inputJson, ['name', 'shape'], 'input', fail);
  const inputName = string(inputJson.name, 'input.name', fail);
  const inputShape = array(inputJson.shape, 'input.shape', fail) as (string | number)[];
  if (
    inputShape.length !== 3 ||
    inputShape[0] !== 'batch' ||
    inputShape[1] !== windowFrames ||
    inputShape[2] !== featureDimension
  )
    fail(`"input.shape" is ${JSON.stringify(inputShape)}; expected ["batch", ${windowFrames}, ${featureDimension}]`);

  const outputJson = record(root.output, 'output', fail);
  onlyFields(outputJson, ['name', 'frameRateHz', 'faps', 'units'], 'output', fail);
  const output = {
    name: string(outputJson.name, 'output.name', fail),
    frameRateHz: positiveNumber(outputJson.frameRateHz, 'output.frameRateHz', fail),
    faps: fapNumbers(outputJson.faps, 'output.faps', fail),
    units: string(outputJson.units, 'output.units', fail),
  };
  if (output.frameRateHz > SIDECAR_LIMITS.frameRateHz)
    fail(`"output.frameRateHz" is ${output.frameRateHz}; at most ${SIDECAR_LIMITS.frameRateHz} Hz is supported`);
  if (output.units !== 'FAP') fail(`"output.units" is "${output.units}"; this runtime reads "FAP"`);

  const decodeJson = record(root.decode, 'decode', fail);
  const decodeKind = oneOf(decodeJson.kind, DECODE_KINDS, 'decode.kind', fail);
  let decode: DecodeConfig = { kind: 'direct' };
  if (decodeKind === 'binary_pattern') {
    onlyFields(decodeJson, ['kind', 'bits'], 'decode', fail);
    decode = {
      kind: 'binary_pattern',
      bits: boundedInteger(decodeJson.bits, 'decode.bits', 1, SIDECAR_LIMITS.bits, fail),
    };
  } else onlyFields(decodeJson, ['kind'], 'decode (kind "direct")', fail);
  if (decodeKind === 'binary_pattern' && root.patterns === undefined)
    fail('"patterns" is required by decode.kind "binary_pattern"');
  const patterns = root.patterns === undefined ? undefined : patternBook(root.patterns, output.faps, fail);
  if (patterns && decode.kind === 'binary_pattern' && patterns.centroids.length > 2 ** decode.bits)
    fail(
      `"patterns.centroids" has ${patterns.centroids.length} patterns; decode.bits = ${decode.bits} indexes ${2 ** decode.bits}`,
    );

  const smoothing = smoothingConfig(root.smoothing, fail);
  if (root.createdBy !== undefined && typeof root.createdBy !== 'string') fail('"createdBy" must be a string');
  let sequence: ModelSidecar['sequence'];
  if (root.sequence !== undefined) {
    const sequenceJson = record(root.sequence, 'sequence', fail);
    onlyFields(sequenceJson, ['modelFile', 'framesPerOutput'], 'sequence', fail);
    sequence = {
      modelFile: string(sequenceJson.modelFile, 'sequence.modelFile', fail),
      framesPerOutput: boundedInteger(sequenceJson.framesPerOutput, 'sequence.framesPerOutput', 1, 1000, fail),
    };
  }

  let streaming: ModelSidecar['streaming'];
  if (root.streaming !== undefined) {
    const streamingJson = record(root.streaming, 'streaming', fail);
    onlyFields(streamingJson, ['modelFile', 'framesPerOutput', 'stateShape'], 'streaming', fail);
    const shape = array(streamingJson.stateShape, 'streaming.stateShape', fail);
    if (shape.length !== 2) fail(`"streaming.stateShape" has ${shape.length} sizes; it is [positions, channels]`);
    streaming = {
      modelFile: string(streamingJson.modelFile, 'streaming.modelFile', fail),
      framesPerOutput: boundedInteger(streamingJson.framesPerOutput, 'streaming.framesPerOutput', 1, 1000, fail),
      stateShape: [
        boundedInteger(shape[0], 'streaming.stateShape[0]', 1, 100000, fail),
        boundedInteger(shape[1], 'streaming.stateShape[1]', 1, 100000, fail),
      ],
    };
  }

  return {
    name,
    preset,
    modelFile,
    features,
    featureNames,
    featureDimension,
    normalization,
    context,
    lookaheadSeconds,
    input: { name: inputName, shape: inputShape },
    output,
    decode,
    ...(patterns ? { patterns } : {}),
    smoothing,
    training: root.training === undefined ? {} : record(root.training, 'training', fail),
    metrics: root.metrics === undefined ? {} : record(root.metrics, 'metrics', fail),
    ...(sequence ? { sequence } : {}),
    ...(streaming ? { streaming } : {}),
  };
}

function patternBook(value: unknown, outputFaps: readonly number[], fail: Fail): PatternBook {
  const patternsJson = record(value, 'patterns', fail);
  onlyFields(patternsJson, ['faps', 'centroids'], 'patterns', fail);
  const faps = fapNumbers(patternsJson.faps, 'patterns.faps', fail);
  const centroidRows = array(patternsJson.centroids, 'patterns.centroids', fail);
  if (centroidRows.length === 0) fail('"patterns.centroids" is empty');
  if (centroidRows.length > SIDECAR_LIMITS.patterns)
    fail(`"patterns.centroids" has ${centroidRows.length} patterns; at most ${SIDECAR_LIMITS.patterns} are supported`);
  for (const [index, row] of centroidRows.entries())
    if (Array.isArray(row) && row.length > SIDECAR_LIMITS.faps)
      fail(`"patterns.centroids[${index}]" has ${row.length} values; at most ${SIDECAR_LIMITS.faps} (one per FAP)`);
  if (faps.join() !== outputFaps.join())
    fail(`"patterns.faps" ${JSON.stringify(faps)} differ from "output.faps" ${JSON.stringify(outputFaps)}`);
  const centroids = centroidRows.map((row, index) =>
    finiteVector(row, faps.length, `patterns.centroids[${index}]`, fail),
  );
  return { faps, centroids };
}

function smoothingConfig(value: unknown, fail: Fail): SmoothingConfig {
  const smoothingJson = record(value, 'smoothing', fail);
  const kind = oneOf(smoothingJson.kind, ['none', 'linear_interpolation'] as const, 'smoothing.kind', fail);
  if (kind === 'none') {
    onlyFields(smoothingJson, ['kind'], 'smoothing (kind "none")', fail);
    return { kind, parameters: {} };
  }
  onlyFields(smoothingJson, ['kind', 'movingAverageFrames'], 'smoothing', fail);
  const frames = boundedInteger(
    smoothingJson.movingAverageFrames,
    'smoothing.movingAverageFrames',
    1,
    SIDECAR_LIMITS.movingAverageFrames,
    fail,
  );
  if (frames % 2 === 0) fail(`"smoothing.movingAverageFrames" must be odd, not ${frames}`);
  return { kind, parameters: { movingAverageFrames: frames } };
}

type Fail = (problem: string) => never;

function record(value: unknown, field: string, fail: Fail): Record<string, unknown> {
  if (typeof value !== 'object' || value === null || Array.isArray(value)) fail(`"${field}" must be an object`);
  return value as Record<string, unknown>;
}

function array(value: unknown, field: string, fail: Fail): unknown[] {
  if (!Array.isArray(value)) fail(`"${field}" must be an array`);
  return value as unknown[];
}

function string(value: unknown, field: string, fail: Fail): string {
  if (typeof value !== 'string' || value.length === 0) fail(`"${field}" must be a non-empty string`);
  if ([...(value as string)].length > SIDECAR_LIMITS.nameLength)
    fail(`"${field}" is longer than ${SIDECAR_LIMITS.nameLength} characters`);
  return value as string;
}

function stringArray(value: unknown, field: string, maxLength: number, fail: Fail): string[] {
  const items = array(value, field, fail);
  if (items.length === 0 || items.length > maxLength)
    fail(`"${field}" has ${items.length} entries; 1 to ${maxLength} are supported`);
  return items.map((item, index) => string(item, `${field}[${index}]`, fail));
}

/** Refuses fields the contract does not define: a newer exporter's sidecar fails loudly, not half-read. */
function onlyFields(value: Record<string, unknown>, known: readonly string[], field: string, fail: Fail): void {
  const unknown = Object.keys(value).filter((key) => !known.includes(key));
  if (unknown.length > 0)
    fail(
      `${field} has fields this runtime does not know: ${unknown
        .slice(0, 5)
        .map((key) => `"${key}"`)
        .join(', ')}`,
    );
}

function finiteNumber(value: unknown, field: string, fail: Fail): number {
  if (typeof value !== 'number' || !Number.isFinite(value)) fail(`"${field}" must be a finite number`);
  return value as number;
}

function positiveNumber(value: unknown, field: string, fail: Fail): number {
  const number = finiteNumber(value, field, fail);
  if (!(number > 0)) fail(`"${field}" must be > 0, not ${number}`);
  return number;
}

function nonNegativeNumber(value: unknown, field: string, fail: Fail): number {
  const number = finiteNumber(value, field, fail);
  if (number < 0) fail(`"${field}" must be >= 0, not ${number}`);
  return number;
}

function nonNegativeInteger(value: unknown, field: string, fail: Fail): number {
  const number = nonNegativeNumber(value, field, fail);
  if (!Number.isInteger(number)) fail(`"${field}" must be an integer, not ${number}`);
  return number;
}

function boundedInteger(value: unknown, field: string, min: number, max: number, fail: Fail): number {
  const number = nonNegativeInteger(value, field, fail);
  if (number < min || number > max) fail(`"${field}" is ${number}; this runtime supports ${min} to ${max}`);
  return number;
}

function oneOf<const T extends readonly string[]>(value: unknown, allowed: T, field: string, fail: Fail): T[number] {
  if (typeof value !== 'string' || !allowed.includes(value))
    fail(`"${field}" is ${JSON.stringify(value)}; this runtime implements ${allowed.map((a) => `"${a}"`).join(', ')}`);
  return value as T[number];
}

function finiteVector(value: unknown, length: number, field: string, fail: Fail): Float32Array {
  const items = array(value, field, fail);
  if (items.length !== length) fail(`"${field}" has ${items.length} values; expected ${length}`);
  return Float32Array.from(items, (item, index) => finiteNumber(item, `${field}[${index}]`, fail));
}

function fapNumbers(value: unknown, field: string, fail: Fail): number[] {
  const items = array(value, field, fail);
  if (items.length === 0) fail(`"${field}" is empty`);
  if (items.length > SIDECAR_LIMITS.faps) fail(`"${field}" has ${items.length} FAPs; there are ${SIDECAR_LIMITS.faps}`);
  const faps = items.map((item, index) => nonNegativeInteger(item, `${field}[${index}]`, fail));
  for (const fap of faps) if (fap < 3 || fap > 68) fail(`"${field}" has FAP ${fap}; low-level FAPs are 3-68`);
  if (new Set(faps).size !== faps.length) fail(`"${field}" repeats a FAP number`);
  return faps;
}
