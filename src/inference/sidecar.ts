// The JSON sidecar of a model (docs/contract.md, formatVersion 1): parsed and checked before any inference, so
// a wrong or foreign file fails at load time with a message naming the field, never later as NaN on a face.
import { SpeechFaceError } from '../errors.ts';

export const SIDECAR_FORMAT = 'speechface-model';
export const SIDECAR_FORMAT_VERSION = 1;

export const DECODE_KINDS = ['direct', 'binary_pattern'] as const;
export type DecodeKind = (typeof DECODE_KINDS)[number];

export const NORMALIZATION_KINDS = ['global', 'causal'] as const;
export type NormalizationKind = (typeof NORMALIZATION_KINDS)[number];

export type DecodeConfig = { kind: 'direct' } | { kind: 'binary_pattern'; bits: number };

export interface NormalizationConfig {
  kind: NormalizationKind;
  /** Per feature dimension, length featureDimension. */
  mean: Float32Array;
  /** Per feature dimension, length featureDimension, all > 0. */
  std: Float32Array;
  /** Any further fields (the causal normaliser's constants), passed to the feature code untouched. */
  extra: Record<string, unknown>;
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
  /** The remaining fields, e.g. a time constant; see training/speechface_training/decode.py. */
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

  const featureDimension = positiveInteger(root.featureDimension, 'featureDimension', fail);
  const featureNames = stringArray(root.featureNames, 'featureNames', fail);
  if (featureNames.length !== featureDimension)
    fail(`"featureNames" has ${featureNames.length} names but featureDimension is ${featureDimension}`);

  const contextJson = record(root.context, 'context', fail);
  const context = {
    pastFrames: nonNegativeInteger(contextJson.pastFrames, 'context.pastFrames', fail),
    futureFrames: nonNegativeInteger(contextJson.futureFrames, 'context.futureFrames', fail),
  };
  const windowFrames = context.pastFrames + 1 + context.futureFrames;

  const normalizationJson = record(root.normalization, 'normalization', fail);
  const { kind: normalizationKind, mean: meanJson, std: stdJson, ...normalizationExtra } = normalizationJson;
  const normalization: NormalizationConfig = {
    kind: oneOf(normalizationKind, NORMALIZATION_KINDS, 'normalization.kind', fail),
    mean: finiteVector(meanJson, featureDimension, 'normalization.mean', fail),
    std: finiteVector(stdJson, featureDimension, 'normalization.std', fail),
    extra: normalizationExtra,
  };
  if (normalization.std.some((value) => !(value > 0))) fail('"normalization.std" has a value that is not > 0');

  const inputJson = record(root.input, 'input', fail);
  const inputShape = array(inputJson.shape, 'input.shape', fail) as (string | number)[];
  if (inputShape.length !== 3 || inputShape[1] !== windowFrames || inputShape[2] !== featureDimension)
    fail(`"input.shape" is ${JSON.stringify(inputShape)}; expected ["batch", ${windowFrames}, ${featureDimension}]`);

  const outputJson = record(root.output, 'output', fail);
  const output = {
    name: string(outputJson.name, 'output.name', fail),
    frameRateHz: positiveNumber(outputJson.frameRateHz, 'output.frameRateHz', fail),
    faps: fapNumbers(outputJson.faps, 'output.faps', fail),
    units: string(outputJson.units, 'output.units', fail),
  };
  if (output.units !== 'FAP') fail(`"output.units" is "${output.units}"; this runtime reads "FAP"`);

  const decodeJson = record(root.decode, 'decode', fail);
  const decodeKind = oneOf(decodeJson.kind, DECODE_KINDS, 'decode.kind', fail);
  let decode: DecodeConfig = { kind: 'direct' };
  let patterns: PatternBook | undefined;
  if (decodeKind === 'binary_pattern') {
    const bits = positiveInteger(decodeJson.bits, 'decode.bits', fail);
    if (bits > 16) fail(`"decode.bits" is ${bits}; at most 16 are supported`);
    decode = { kind: 'binary_pattern', bits };
    const patternsJson = record(root.patterns, 'patterns (required by decode.kind "binary_pattern")', fail);
    const faps = fapNumbers(patternsJson.faps, 'patterns.faps', fail);
    const centroidRows = array(patternsJson.centroids, 'patterns.centroids', fail);
    if (centroidRows.length === 0) fail('"patterns.centroids" is empty');
    const centroids = centroidRows.map((row, index) =>
      finiteVector(row, faps.length, `patterns.centroids[${index}]`, fail),
    );
    patterns = { faps, centroids };
    if (faps.join() !== output.faps.join())
      fail(`"patterns.faps" ${JSON.stringify(faps)} differ from "output.faps" ${JSON.stringify(output.faps)}`);
  }

  const smoothingJson = record(root.smoothing ?? { kind: 'none' }, 'smoothing', fail);
  const { kind: smoothingKind, ...smoothingParameters } = smoothingJson;
  const smoothing: SmoothingConfig = {
    kind: string(smoothingKind, 'smoothing.kind', fail),
    parameters: smoothingParameters,
  };

  return {
    name: string(root.name, 'name', fail),
    preset: string(root.preset, 'preset', fail),
    modelFile: string(root.modelFile, 'modelFile', fail),
    features: record(root.features, 'features', fail),
    featureNames,
    featureDimension,
    normalization,
    context,
    lookaheadSeconds: nonNegativeNumber(root.lookaheadSeconds, 'lookaheadSeconds', fail),
    input: { name: string(inputJson.name, 'input.name', fail), shape: inputShape },
    output,
    decode,
    ...(patterns ? { patterns } : {}),
    smoothing,
    training: root.training === undefined ? {} : record(root.training, 'training', fail),
    metrics: root.metrics === undefined ? {} : record(root.metrics, 'metrics', fail),
  };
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
  return value as string;
}

function stringArray(value: unknown, field: string, fail: Fail): string[] {
  return array(value, field, fail).map((item, index) => string(item, `${field}[${index}]`, fail));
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

function positiveInteger(value: unknown, field: string, fail: Fail): number {
  const number = nonNegativeInteger(value, field, fail);
  if (number === 0) fail(`"${field}" must be > 0`);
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
  const faps = array(value, field, fail).map((item, index) => positiveInteger(item, `${field}[${index}]`, fail));
  if (faps.length === 0) fail(`"${field}" is empty`);
  for (const fap of faps) if (fap < 3 || fap > 68) fail(`"${field}" has FAP ${fap}; low-level FAPs are 3-68`);
  if (new Set(faps).size !== faps.length) fail(`"${field}" repeats a FAP number`);
  return faps;
}
