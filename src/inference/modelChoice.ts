// Which model serves which source: `live` sources (microphone, MediaStream, media element) are analysed as they
// are heard, so their model may look ahead only a little; `playback` sources (bufferSource, pushSource/TTS) are at
// hand before they are heard, so theirs may look further ahead. `SpeechFace.create({ model })` takes one model for
// both, one per kind, or a shipped model's name; this module turns that option into one source per kind.
import { SpeechFaceError } from '../errors.ts';
import type { ModelSource } from './loadModel.ts';

export const MODEL_KINDS = ['live', 'playback'] as const;
/** `live`: microphone, MediaStream, media element; `playback`: bufferSource, pushSource (TTS), the CLI. */
export type ModelKind = (typeof MODEL_KINDS)[number];

/** One model per kind of source; a kind left out gets its shipped default. */
export type ModelsByKind = { readonly [K in ModelKind]?: ModelSource | ShippedModelName };

export const SHIPPED_MODEL_NAMES = ['live', 'playback', 'default'] as const;
/** A model that ships with the library, by name: resolved next to the library's code (docs/packaging.md). */
export type ShippedModelName = (typeof SHIPPED_MODEL_NAMES)[number];

/** What `SpeechFaceOptions.model` takes: one model for every source, a shipped model's name, or one per kind. */
export type ModelChoice = ModelSource | ShippedModelName | ModelsByKind;

/**
 * The shipped model each kind of source gets when `model` names none for it: `live` (look-ahead 52.5 ms) and
 * `playback` (242.5 ms), the issue-9 models whose lips close on every voice (public/models/live.md, playback.md);
 * `default`, the single model before them, stays shipped under its name.
 */
export const DEFAULT_MODEL_NAMES: Readonly<Record<ModelKind, ShippedModelName>> = {
  live: 'live',
  playback: 'playback',
};

/**
 * The shipped models' files. Each URL is a literal `new URL('…', import.meta.url)` in its own statement, so that
 * the library build and the user's bundler copy the files and serve them from the page's origin (docs/packaging.md).
 */
export function shippedModelSource(name: ShippedModelName): ModelSource {
  switch (name) {
    case 'live':
      return {
        sidecarUrl: new URL('../../public/models/live.json', import.meta.url).href,
        onnxUrl: new URL('../../public/models/live.onnx', import.meta.url).href,
        streamingOnnxUrl: new URL('../../public/models/live.streaming.onnx', import.meta.url).href,
      };
    case 'playback':
      return {
        sidecarUrl: new URL('../../public/models/playback.json', import.meta.url).href,
        onnxUrl: new URL('../../public/models/playback.onnx', import.meta.url).href,
        streamingOnnxUrl: new URL('../../public/models/playback.streaming.onnx', import.meta.url).href,
      };
    case 'default':
      return {
        sidecarUrl: new URL('../../public/models/default.json', import.meta.url).href,
        onnxUrl: new URL('../../public/models/default.onnx', import.meta.url).href,
        streamingOnnxUrl: new URL('../../public/models/default.streaming.onnx', import.meta.url).href,
      };
  }
}

/** The names and the sources behind them, injectable for tests of the choice itself. */
export interface ShippedModels {
  readonly names: readonly string[];
  readonly defaults: Readonly<Record<ModelKind, string>>;
  source(name: string): ModelSource;
}

export const SHIPPED_MODELS: ShippedModels = {
  names: SHIPPED_MODEL_NAMES,
  defaults: DEFAULT_MODEL_NAMES,
  source: (name) => shippedModelSource(name as ShippedModelName),
};

function describe(value: unknown): string {
  return typeof value === 'string' ? JSON.stringify(value) : value === null ? 'null' : typeof value;
}

/**
 * One model source per kind from `SpeechFaceOptions.model` (undefined: the shipped defaults). A shipped name
 * ('default') becomes its files next to the library's code; any other string is a sidecar URL. Throws
 * INVALID_OPTIONS for anything else.
 */
export function resolveModelChoice(
  choice: unknown,
  shipped: ShippedModels = SHIPPED_MODELS,
): Record<ModelKind, ModelSource> {
  const one = (value: unknown, where: string): ModelSource => {
    if (typeof value === 'string') return shipped.names.includes(value) ? shipped.source(value) : value;
    if (value instanceof URL) return value;
    if (typeof value === 'object' && value !== null && ('sidecarUrl' in value || 'sidecar' in value))
      return value as ModelSource;
    throw new SpeechFaceError(
      'INVALID_OPTIONS',
      `${where} must be a sidecar URL, a shipped model's name (${shipped.names.map((name) => `"${name}"`).join(', ')}), ` +
        `{ sidecarUrl, onnxUrl? } or { sidecar, onnx }; got ${describe(value)}`,
    );
  };
  if (choice === undefined)
    return { live: one(shipped.defaults.live, 'live'), playback: one(shipped.defaults.playback, 'playback') };
  const isOneModel =
    typeof choice !== 'object' ||
    choice === null ||
    choice instanceof URL ||
    'sidecarUrl' in choice ||
    'sidecar' in choice;
  if (isOneModel) {
    const model = one(choice, 'options.model');
    return { live: model, playback: model };
  }
  const keys = Object.keys(choice);
  if (keys.length === 0 || !keys.every((key) => (MODEL_KINDS as readonly string[]).includes(key)))
    throw new SpeechFaceError(
      'INVALID_OPTIONS',
      'options.model must be one model (a sidecar URL, a shipped name, { sidecarUrl } or { sidecar, onnx }) or one ' +
        `per kind of source ({ live?, playback? }); got an object with keys ${JSON.stringify(keys)}`,
    );
  const byKind = choice as ModelsByKind;
  return {
    live: one(byKind.live ?? shipped.defaults.live, 'options.model.live'),
    playback: one(byKind.playback ?? shipped.defaults.playback, 'options.model.playback'),
  };
}

/**
 * Whether two resolved sources name the same model, so it is loaded once: the same object, or the same URLs.
 * Two byte-array sources are the same only as the same object.
 */
export function sameModelSource(a: ModelSource, b: ModelSource): boolean {
  if (a === b) return true;
  const urls = (source: ModelSource): string | undefined => {
    if (typeof source === 'string' || source instanceof URL) return JSON.stringify([String(source)]);
    if ('sidecarUrl' in source)
      return JSON.stringify(
        [source.sidecarUrl, source.onnxUrl, source.sequenceOnnxUrl, source.streamingOnnxUrl].map((url) =>
          url === undefined ? null : String(url),
        ),
      );
    return undefined;
  };
  const first = urls(a);
  return first !== undefined && first === urls(b);
}
