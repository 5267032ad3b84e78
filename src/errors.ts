// Typed errors: every failure a user can meet carries a stable `code` and a message that says what went wrong
// and how to fix it. Anyone in the library may throw these.

/** The closed set of error codes, each with the fix that ends every message of that code. */
export const SPEECHFACE_ERROR_FIXES = {
  MODEL_LOAD_FAILED: 'check that the model URL is right and served (sidecar NAME.json next to NAME.onnx)',
  MODEL_INCOMPATIBLE: 'use a model exported by this version of speechface_training, or upgrade speechface',
  INFERENCE_FAILED: 'check that onnxruntime-web loaded (wasmPaths) and that the model matches its sidecar',
  MICROPHONE_PERMISSION_DENIED: 'allow microphone access for this page in the browser settings and try again',
  NO_INPUT_DEVICE: 'plug in or enable a microphone, or connect another source (media element, stream, buffer)',
  UNSUPPORTED_INPUT: 'pass mono or stereo PCM audio: a WAV (8/16/24/32-bit PCM or 32-bit float) or Float32Array',
  AUDIO_CONTEXT_SUSPENDED:
    'the browser suspended audio until the user interacts: call `await speechFace.resume()` from a click or key handler',
  INVALID_OPTIONS: 'correct the option named in this message (see docs/api-runtime.md)',
  INVALID_STATE: 'create a new SpeechFace, or wait for `create()` to finish before using it',
} as const;

export type SpeechFaceErrorCode = keyof typeof SPEECHFACE_ERROR_FIXES;

export class SpeechFaceError extends Error {
  override readonly name = 'SpeechFaceError';
  readonly code: SpeechFaceErrorCode;

  /**
   * @param code what kind of failure, stable across versions
   * @param problem what went wrong, naming the value or file at fault; the code's fix is appended
   */
  constructor(code: SpeechFaceErrorCode, problem: string, options?: { cause?: unknown }) {
    super(`${code}: ${problem}. Fix: ${SPEECHFACE_ERROR_FIXES[code]}.`, options);
    this.code = code;
  }
}

export function isSpeechFaceError(value: unknown, code?: SpeechFaceErrorCode): value is SpeechFaceError {
  return value instanceof SpeechFaceError && (code === undefined || value.code === code);
}
