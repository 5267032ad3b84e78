// The element's attributes read into typed values: pure functions, so Node tests cover them. A malformed value is a
// SpeechFaceError naming the attribute, the value and what it takes.
import { SpeechFaceError } from '../errors.ts';
import { EXPRESSIONS, type ExpressionName } from '../fap/expressions.ts';
import type { SpeechFaceOptions } from '../speechface.ts';

/** Every attribute `<speech-face>` observes. */
export const SPEECH_FACE_ATTRIBUTES = [
  'model',
  'avatar',
  'expression',
  'idle',
  'muted',
  'label',
  'wasm-paths',
  'worklet-url',
  'worker-url',
  'onnx-runtime-url',
] as const;

export type SpeechFaceAttribute = (typeof SPEECH_FACE_ATTRIBUTES)[number];

/** The accessible name when no `label` attribute is given. */
export const DEFAULT_LABEL = 'A talking face';

/** `expression="joy"` or `expression="joy 0.6"`: an MPEG-4 expression and its intensity 0..1. */
export interface ExpressionSetting {
  name: ExpressionName;
  intensity: number;
}

const ON = ['', 'true', 'on', 'yes'];
const OFF = ['false', 'off', 'no', 'none'];

/**
 * `idle` is on unless the attribute says otherwise: absent, `idle`, `idle="on"`/`"true"` → true; `"off"`,
 * `"false"`, `"none"` → false.
 */
export function parseIdleAttribute(value: string | null): boolean {
  if (value === null) return true;
  const word = value.trim().toLowerCase();
  if (ON.includes(word)) return true;
  if (OFF.includes(word)) return false;
  throw new SpeechFaceError('INVALID_OPTIONS', `<speech-face idle="${value}"> takes "on" or "off"`);
}

/** `expression`: absent or empty → none (neutral); else a name of EXPRESSIONS, optionally followed by 0..1. */
export function parseExpressionAttribute(value: string | null): ExpressionSetting | null {
  if (value === null || value.trim() === '') return null;
  const [name, intensityText, ...rest] = value.trim().split(/\s+/);
  const known = (EXPRESSIONS as readonly string[]).includes(name!.toLowerCase());
  if (!known)
    throw new SpeechFaceError(
      'UNKNOWN_VISEME_OR_EXPRESSION',
      `<speech-face expression="${value}">: unknown expression '${name}' (one of ${EXPRESSIONS.join(', ')})`,
    );
  const intensity = intensityText === undefined ? 1 : Number(intensityText);
  if (rest.length > 0 || !(intensity >= 0 && intensity <= 1))
    throw new SpeechFaceError(
      'INVALID_OPTIONS',
      `<speech-face expression="${value}"> takes a name and an optional intensity 0-1, e.g. "joy 0.6"`,
    );
  return { name: name!.toLowerCase() as ExpressionName, intensity };
}

/**
 * A URL attribute (`model`, `avatar`, `worklet-url`, `worker-url`, `wasm-paths`, `onnx-runtime-url`): absent or
 * blank → undefined, else trimmed.
 */
export function parseUrlAttribute(value: string | null): string | undefined {
  const url = value?.trim();
  return url ? url : undefined;
}

/** The attributes that set a runtime option (a URL each), and the SpeechFaceOptions field each sets. */
export const RUNTIME_URL_ATTRIBUTES = {
  model: 'model',
  'wasm-paths': 'wasmPaths',
  'worklet-url': 'workletUrl',
  'worker-url': 'workerUrl',
  'onnx-runtime-url': 'onnxRuntimeUrl',
} as const satisfies Partial<Record<SpeechFaceAttribute, keyof SpeechFaceOptions>>;

/** `options` with the value of each runtime URL attribute that is set (not blank) in its field: attributes win. */
export function withRuntimeUrlAttributes<T extends SpeechFaceOptions>(
  options: T,
  attribute: (name: keyof typeof RUNTIME_URL_ATTRIBUTES) => string | null,
): T {
  const result = { ...options };
  for (const [name, field] of Object.entries(RUNTIME_URL_ATTRIBUTES) as [
    keyof typeof RUNTIME_URL_ATTRIBUTES,
    string,
  ][]) {
    const url = parseUrlAttribute(attribute(name));
    if (url !== undefined) (result as Record<string, unknown>)[field] = url;
  }
  return result;
}

/** The accessible name: the `label` attribute, or DEFAULT_LABEL when it is absent or blank. */
export function labelOf(value: string | null): string {
  return value?.trim() || DEFAULT_LABEL;
}
