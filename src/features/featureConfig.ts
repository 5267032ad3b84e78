import { SpeechFaceError } from '../errors.ts';

/**
 * The sidecar's `features` object: exactly what `training/speechface_training/features/config.py`
 * (`FeatureConfig.to_dict()`) writes, field for field; see that file for the meaning of every default.
 * Frequencies in Hz, lengths in samples, levels in dB(FS).
 */

/** The feature configuration format this runtime reads (config.py `CONFIG_FORMAT_VERSION`). */
export const FEATURE_CONFIG_FORMAT_VERSION = 1;

export interface LpcConfig {
  /** All-pole model order p. */
  order: number;
  /** Cepstra c1..cN kept (c0 never). */
  cepstrumCount: number;
  /** Added to r[0] before Levinson–Durbin (amplitude² summed over the frame). */
  autocorrelationFloor: number;
}

export interface MelConfig {
  bandCount: number;
  lowHz: number;
  highHz: number;
  melScale: 'htk';
  /** Band power floor before log10, power-spectrum units. */
  powerFloor: number;
}

export interface RastaPlpConfig {
  bandCount: number;
  /** Centre of the first critical band, Hz. */
  lowHz: number;
  /** Centre of the last critical band, Hz. */
  highHz: number;
  barkScale: 'hermansky';
  maskingCurve: 'hermansky1990';
  logFloor: number;
  /** RASTA FIR taps applied to x[t], x[t−1] … x[t−4]. */
  rastaNumerator: readonly number[];
  rastaPole: number;
  equalLoudness: 'hermansky1990';
  compressionExponent: number;
  order: number;
  cepstrumCount: number;
  lifterExponent: number;
  autocorrelationFloor: number;
}

export interface PitchConfig {
  method: 'yin';
  minHz: number;
  maxHz: number;
  threshold: number;
  minEnergyDb: number;
  referenceHz: number;
  unvoicedValue: number;
  includeVoicing: boolean;
}

export interface EnergyConfig {
  floorDb: number;
}

export interface FeatureNormalizationConfig {
  kind: 'causal' | 'global';
  timeConstantSeconds: number;
  priorWeightSeconds: number;
  stdFloor: number;
}

export interface FeatureConfig {
  preset: string;
  sampleRateHz: number;
  windowLengthSamples: number;
  hopLengthSamples: number;
  fftSize: number;
  window: 'hamming';
  preEmphasis: number;
  lpc: LpcConfig | null;
  mel: MelConfig | null;
  rastaPlp: RastaPlpConfig | null;
  pitch: PitchConfig;
  energy: EnergyConfig;
  normalization: FeatureNormalizationConfig;
  formatVersion: number;
}

type FieldKind = 'number' | 'integer' | 'string' | 'boolean' | 'numbers' | readonly string[];

const LPC_FIELDS = { order: 'integer', cepstrumCount: 'integer', autocorrelationFloor: 'number' } as const;
const MEL_FIELDS = {
  bandCount: 'integer',
  lowHz: 'number',
  highHz: 'number',
  melScale: ['htk'],
  powerFloor: 'number',
} as const;
const RASTA_PLP_FIELDS = {
  bandCount: 'integer',
  lowHz: 'number',
  highHz: 'number',
  barkScale: ['hermansky'],
  maskingCurve: ['hermansky1990'],
  logFloor: 'number',
  rastaNumerator: 'numbers',
  rastaPole: 'number',
  equalLoudness: ['hermansky1990'],
  compressionExponent: 'number',
  order: 'integer',
  cepstrumCount: 'integer',
  lifterExponent: 'number',
  autocorrelationFloor: 'number',
} as const;
const PITCH_FIELDS = {
  method: ['yin'],
  minHz: 'number',
  maxHz: 'number',
  threshold: 'number',
  minEnergyDb: 'number',
  referenceHz: 'number',
  unvoicedValue: 'number',
  includeVoicing: 'boolean',
} as const;
const ENERGY_FIELDS = { floorDb: 'number' } as const;
const NORMALIZATION_FIELDS = {
  kind: ['causal', 'global'],
  timeConstantSeconds: 'number',
  priorWeightSeconds: 'number',
  stdFloor: 'number',
} as const;
const TOP_FIELDS = {
  preset: 'string',
  sampleRateHz: 'number',
  windowLengthSamples: 'integer',
  hopLengthSamples: 'integer',
  fftSize: 'integer',
  window: ['hamming'],
  preEmphasis: 'number',
  formatVersion: 'integer',
} as const;
const BLOCKS = ['lpc', 'mel', 'rastaPlp', 'pitch', 'energy', 'normalization'] as const;

function fail(message: string): never {
  throw new SpeechFaceError('INVALID_FEATURE_CONFIG', message);
}

function isRecord(value: unknown): value is Record<string, unknown> {
  return typeof value === 'object' && value !== null && !Array.isArray(value);
}

function checkValue(where: string, value: unknown, kind: FieldKind): unknown {
  if (Array.isArray(kind)) {
    if (typeof value !== 'string' || !kind.includes(value)) {
      fail(
        `${where} is ${JSON.stringify(value)}: this runtime implements only ${kind.map((k) => `'${k}'`).join(', ')}`,
      );
    }
    return value;
  }
  switch (kind) {
    case 'number':
      if (typeof value !== 'number' || !Number.isFinite(value))
        fail(`${where} must be a finite number, got ${JSON.stringify(value)}`);
      return value;
    case 'integer':
      if (typeof value !== 'number' || !Number.isInteger(value))
        fail(`${where} must be an integer, got ${JSON.stringify(value)}`);
      return value;
    case 'string':
      if (typeof value !== 'string') fail(`${where} must be a string, got ${JSON.stringify(value)}`);
      return value;
    case 'boolean':
      if (typeof value !== 'boolean') fail(`${where} must be true or false, got ${JSON.stringify(value)}`);
      return value;
    case 'numbers':
      if (!Array.isArray(value) || !value.every((item) => typeof item === 'number' && Number.isFinite(item))) {
        fail(`${where} must be an array of finite numbers, got ${JSON.stringify(value)}`);
      }
      return [...value] as number[];
    default:
      return fail(`internal: unknown field kind for ${where}`);
  }
}

/** Copy the fields of `fields` from `data`, refusing unknown and missing keys (as config.py's from_dict does). */
function parseObject(where: string, data: unknown, fields: Record<string, FieldKind>, extra: readonly string[] = []) {
  if (!isRecord(data)) fail(`${where} must be an object, got ${JSON.stringify(data)}`);
  const names = [...Object.keys(fields), ...extra];
  const unknown = Object.keys(data).filter((key) => !names.includes(key));
  const missing = names.filter((key) => !(key in data));
  if (unknown.length > 0) {
    fail(
      `${where} has fields this runtime does not implement: ${unknown.join(', ')} (update speechface, or re-export the model)`,
    );
  }
  if (missing.length > 0) fail(`${where} lacks fields ${missing.join(', ')}: write it with FeatureConfig.to_dict()`);
  const out: Record<string, unknown> = {};
  for (const [name, kind] of Object.entries(fields)) out[name] = checkValue(`${where}.${name}`, data[name], kind);
  return out;
}

/**
 * The bounds of training/speechface_training/sidecar.schema.json (`$defs.features`), checked before any feature
 * code allocates by them: a sidecar that claims a 2^30-point FFT or 100 000 mel bands is refused, not run.
 * tests/unit/contract/sidecarSchema.test.ts proves this file accepts exactly what the schema accepts.
 */
export const FEATURE_CONFIG_LIMITS = {
  sampleRateHz: [1000, 192_000],
  windowLengthSamples: [2, 65_536],
  hopLengthSamples: [1, 65_536],
  fftSize: [2, 65_536],
  lpcOrder: [1, 100],
  cepstrumCount: [1, 100],
  melBandCount: [1, 256],
  rastaPlpBandCount: [3, 256],
  rastaPlpOrder: [1, 100],
} as const satisfies Record<string, readonly [number, number]>;

function checkWithin(where: string, value: number, [min, max]: readonly [number, number]): void {
  if (!(value >= min && value <= max)) fail(`${where} must be in [${min}, ${max}], got ${value}`);
}

/** The bounds and signs the schema states, field by field (before the checks across fields below). */
function checkSchemaBounds(config: FeatureConfig): void {
  const limits = FEATURE_CONFIG_LIMITS;
  if (config.preset.length === 0 || config.preset.length > 1000) fail('features.preset must be a non-empty name');
  if (!Number.isInteger(config.sampleRateHz))
    fail(`features.sampleRateHz must be a whole number of Hz, got ${config.sampleRateHz}`);
  checkWithin('features.sampleRateHz', config.sampleRateHz, limits.sampleRateHz);
  checkWithin('features.windowLengthSamples', config.windowLengthSamples, limits.windowLengthSamples);
  checkWithin('features.hopLengthSamples', config.hopLengthSamples, limits.hopLengthSamples);
  checkWithin('features.fftSize', config.fftSize, limits.fftSize);
  const { lpc, mel, rastaPlp: plp, pitch, normalization } = config;
  if (lpc) {
    checkWithin('features.lpc.order', lpc.order, limits.lpcOrder);
    checkWithin('features.lpc.cepstrumCount', lpc.cepstrumCount, limits.cepstrumCount);
    if (!(lpc.autocorrelationFloor >= 0)) fail('features.lpc.autocorrelationFloor must be >= 0');
  }
  if (mel) {
    checkWithin('features.mel.bandCount', mel.bandCount, limits.melBandCount);
    if (!(mel.powerFloor > 0)) fail('features.mel.powerFloor must be > 0');
  }
  if (plp) {
    checkWithin('features.rastaPlp.bandCount', plp.bandCount, limits.rastaPlpBandCount);
    checkWithin('features.rastaPlp.order', plp.order, limits.rastaPlpOrder);
    checkWithin('features.rastaPlp.cepstrumCount', plp.cepstrumCount, limits.cepstrumCount);
    if (!(plp.logFloor > 0 && plp.autocorrelationFloor >= 0))
      fail('features.rastaPlp.logFloor must be > 0 and autocorrelationFloor >= 0');
  }
  if (!(pitch.minHz > 0 && pitch.maxHz > 0)) fail('features.pitch.minHz and maxHz must be > 0 Hz');
  if (!(normalization.priorWeightSeconds >= 0))
    fail(`features.normalization.priorWeightSeconds must be >= 0 s, got ${normalization.priorWeightSeconds}`);
}

/** The checks of config.py `validate_config`, same order, same wording where possible. */
function validateFeatureConfig(config: FeatureConfig): void {
  checkSchemaBounds(config);
  if (!(config.sampleRateHz > 0))
    fail(`features.sampleRateHz must be a positive number of Hz, got ${config.sampleRateHz}`);
  if (config.windowLengthSamples < 2 || config.hopLengthSamples < 1) {
    fail('features.windowLengthSamples must be ≥ 2 and hopLengthSamples ≥ 1');
  }
  if (config.fftSize < config.windowLengthSamples) {
    fail(`features.fftSize (${config.fftSize}) must be ≥ windowLengthSamples (${config.windowLengthSamples})`);
  }
  if ((config.fftSize & (config.fftSize - 1)) !== 0) {
    fail(`features.fftSize ${config.fftSize}: this runtime implements only power-of-two FFT sizes`);
  }
  if (!(config.preEmphasis >= 0 && config.preEmphasis < 1))
    fail(`features.preEmphasis must be in [0, 1), got ${config.preEmphasis}`);
  const nyquistHz = config.sampleRateHz / 2;
  const { lpc, mel, rastaPlp: plp, pitch, normalization } = config;
  if (lpc && !(lpc.order >= 1 && lpc.order < config.windowLengthSamples))
    fail(`features.lpc.order must be in [1, window), got ${lpc.order}`);
  if (lpc && !(lpc.cepstrumCount >= 1)) fail(`features.lpc.cepstrumCount must be ≥ 1, got ${lpc.cepstrumCount}`);
  if (mel && !(mel.lowHz >= 0 && mel.lowHz < mel.highHz && mel.highHz <= nyquistHz && mel.bandCount >= 1)) {
    fail(`features.mel needs 0 ≤ lowHz < highHz ≤ ${nyquistHz} Hz and bandCount ≥ 1`);
  }
  if (plp) {
    if (!(plp.lowHz >= 0 && plp.lowHz < plp.highHz && plp.highHz <= nyquistHz && plp.bandCount >= 3)) {
      fail(`features.rastaPlp needs 0 ≤ lowHz < highHz ≤ ${nyquistHz} Hz and bandCount ≥ 3`);
    }
    if (!(plp.order >= 1 && plp.order < plp.bandCount))
      fail(`features.rastaPlp.order must be in [1, bandCount), got ${plp.order}`);
    if (!(plp.cepstrumCount >= 1)) fail(`features.rastaPlp.cepstrumCount must be ≥ 1, got ${plp.cepstrumCount}`);
    if (plp.rastaNumerator.length !== 5 || !(plp.rastaPole >= 0 && plp.rastaPole < 1)) {
      fail('features.rastaPlp.rastaNumerator must have 5 taps and rastaPole must be in [0, 1)');
    }
  }
  if (!(pitch.minHz > 0 && pitch.minHz < pitch.maxHz && pitch.maxHz < nyquistHz / 2)) {
    fail(`features.pitch needs 0 < minHz < maxHz < ${nyquistHz / 2} Hz`);
  }
  if (!(pitch.referenceHz > 0 && pitch.referenceHz < pitch.minHz)) {
    fail('features.pitch.referenceHz must be below pitch.minHz so that every voiced f0 feature is > 0');
  }
  if (!(normalization.timeConstantSeconds > 0 && normalization.stdFloor > 0)) {
    fail('features.normalization.timeConstantSeconds and stdFloor must be > 0');
  }
}

/**
 * Read a sidecar's `features` object, or throw a `SpeechFaceError` (`INVALID_FEATURE_CONFIG`) that names the field:
 * unknown fields and values this runtime does not implement, missing fields, wrong types, impossible values.
 */
export function parseFeatureConfig(json: unknown): FeatureConfig {
  if (!isRecord(json)) fail(`features must be a JSON object, got ${JSON.stringify(json)}`);
  if (json['formatVersion'] !== FEATURE_CONFIG_FORMAT_VERSION) {
    fail(
      `features.formatVersion is ${JSON.stringify(json['formatVersion'])}; this runtime reads ` +
        `${FEATURE_CONFIG_FORMAT_VERSION}. Use a speechface runtime that matches the model's training package.`,
    );
  }
  const top = parseObject('features', json, TOP_FIELDS, BLOCKS);
  const optional = (name: 'lpc' | 'mel' | 'rastaPlp', fields: Record<string, FieldKind>) =>
    json[name] === null ? null : parseObject(`features.${name}`, json[name], fields);
  const config = {
    ...top,
    lpc: optional('lpc', LPC_FIELDS),
    mel: optional('mel', MEL_FIELDS),
    rastaPlp: optional('rastaPlp', RASTA_PLP_FIELDS),
    pitch: parseObject('features.pitch', json['pitch'], PITCH_FIELDS),
    energy: parseObject('features.energy', json['energy'], ENERGY_FIELDS),
    normalization: parseObject('features.normalization', json['normalization'], NORMALIZATION_FIELDS),
  } as unknown as FeatureConfig;
  validateFeatureConfig(config);
  return config;
}

/** Names of the per-frame features in order (config.py `feature_names`); the length is featureDimension. */
export function featureNames(config: FeatureConfig): string[] {
  const names: string[] = [];
  const numbered = (prefix: string, count: number) => Array.from({ length: count }, (_, i) => `${prefix}${i + 1}`);
  if (config.lpc) names.push(...numbered('lpcc', config.lpc.cepstrumCount));
  if (config.mel) names.push(...numbered('logmel', config.mel.bandCount));
  if (config.rastaPlp) names.push(...numbered('rplp', config.rastaPlp.cepstrumCount));
  names.push('f0');
  if (config.pitch.includeVoicing) names.push('voicing');
  names.push('energy');
  return names;
}

export function featureDimension(config: FeatureConfig): number {
  return featureNames(config).length;
}

/** Longest YIN lag searched, samples: ceil(fs / minHz) (config.py `max_yin_lag`). */
export function maxYinLag(config: FeatureConfig): number {
  return Math.ceil(config.sampleRateHz / config.pitch.minHz);
}

/** Shortest YIN lag searched, samples: max(2, floor(fs / maxHz)) (config.py `min_yin_lag`). */
export function minYinLag(config: FeatureConfig): number {
  return Math.max(2, Math.floor(config.sampleRateHz / config.pitch.maxHz));
}

/** Samples before a frame's start that the F0 tracker reads (config.py `pitch_history_samples`). */
export function pitchHistorySamples(config: FeatureConfig): number {
  return maxYinLag(config) + 1;
}
