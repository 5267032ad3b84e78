// The one error type of the library: every failure a user can meet is a SpeechFaceError with a stable `code` and a
// message `CODE: problem. Fix: fix.` that says what went wrong and how to fix it. Anyone in the library throws these.

/**
 * The closed set of error codes, each with the fix that ends every message of that code. The feature codes
 * (`INVALID_FEATURE_CONFIG` … `UNSUPPORTED_SAMPLE_RATE`) are the Python reference's too
 * (`training/speechface_training/features/errors.py`), so a message from either side names the same problem.
 */
export const SPEECHFACE_ERROR_FIXES = {
  // Loading and running a model.
  MODEL_LOAD_FAILED: 'check that the model URL is right and served (sidecar NAME.json next to NAME.onnx)',
  MODEL_INCOMPATIBLE: 'use a model exported by this version of speechface_training, or upgrade speechface',
  INFERENCE_FAILED: 'check that onnxruntime-web loaded (wasmPaths) and that the model matches its sidecar',
  // Audio sources.
  MICROPHONE_PERMISSION_DENIED: 'allow microphone access for this page in the browser settings and try again',
  NO_INPUT_DEVICE: 'plug in or enable a microphone, or connect another source (media element, stream, buffer)',
  UNSUPPORTED_INPUT: 'pass mono or stereo PCM audio: a WAV (8/16/24/32-bit PCM or 32-bit float) or Float32Array',
  AUDIO_CONTEXT_SUSPENDED:
    'the browser suspended audio until the user interacts: call `await speechFace.resume()` from a click or key handler',
  // Options and lifecycle.
  INVALID_OPTIONS: 'correct the option named in this message (see docs/api-runtime.md)',
  INVALID_STATE: 'create a new SpeechFace, or wait for `create()` to finish before using it',
  LISTENER_FAILED: "fix the exception in your event listener (it is this error's `cause`); the others still ran",
  // Audio features and resampling (codes shared with the Python reference).
  INVALID_FEATURE_CONFIG: 'use a sidecar exported by speechface_training, with the field this message names corrected',
  INVALID_SAMPLE_TYPE: 'pass a Float32Array of mono audio in [-1, 1] (16-bit PCM: divide each value by 32768)',
  NON_FINITE_SAMPLES: 'remove the NaN/Infinity samples from the audio (check the decoder or the DSP before speechface)',
  SAMPLES_OUT_OF_RANGE: 'scale the audio to [-1, 1] (16-bit PCM: divide by 32768; 24-bit: by 8388608)',
  INVALID_NORMALIZATION:
    "check the sidecar's normalization (finite mean and std, one per feature) and featureDimension",
  NON_FINITE_FEATURES: 'this is a bug in speechface: please report it with the audio that caused it',
  UNSUPPORTED_SAMPLE_RATE: 'use an integer sample rate in the range this message names (AudioContext `sampleRate`)',
  // The streaming resampler's own contract.
  OUTPUT_BUFFER_TOO_SMALL: 'size the output buffer with maxOutputLength(input.length) or maxFlushLength()',
  STREAM_ENDED: 'call reset() to start a new stream after flush()',
  // Faces, their layers and avatar bindings.
  INVALID_FACE_OPTIONS: 'correct the option named in this message (see docs/api-face.md)',
  INVALID_FAP_VALUES: 'pass a Float32Array of 69 FAP values indexed by FAP number (createFapValues())',
  UNKNOWN_VISEME_OR_EXPRESSION: 'use a viseme 0-14 (VISEMES) or an expression 0-6 / name (EXPRESSIONS)',
  NO_MORPH_TARGETS: 'pass a glTF scene with morph targets named as ARKit, VRM or Oculus do, or give morphTargetNames',
  FACE_DISPOSED: 'create a new face or binding: this one was disposed',
  AVATAR_LOAD_FAILED:
    'check that the avatar URL is right and served, and that the file is glTF/GLB (a VRM needs `configure({ gltfLoaderPlugins })`)',
  WEBGL_UNAVAILABLE:
    "turn on WebGL 2 (the browser's hardware acceleration setting; a headless browser needs a GPU or SwiftShader), or show the face in a browser that has it",
} as const;

export type SpeechFaceErrorCode = keyof typeof SPEECHFACE_ERROR_FIXES;

export class SpeechFaceError extends Error {
  override readonly name = 'SpeechFaceError';
  readonly code: SpeechFaceErrorCode;
  /** What went wrong, without the code and the fix (for wrapping in another code's message). */
  readonly problem: string;

  /**
   * @param code what kind of failure, stable across versions
   * @param problem what went wrong, naming the value or file at fault; the code's fix is appended
   */
  constructor(code: SpeechFaceErrorCode, problem: string, options?: { cause?: unknown }) {
    super(`${code}: ${problem}. Fix: ${SPEECHFACE_ERROR_FIXES[code]}.`, options);
    this.code = code;
    this.problem = problem;
  }
}

export function isSpeechFaceError(value: unknown, code?: SpeechFaceErrorCode): value is SpeechFaceError {
  return value instanceof SpeechFaceError && (code === undefined || value.code === code);
}
