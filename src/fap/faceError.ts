// Typed errors of the face, its layers and the avatar bindings: a stable code, what went wrong and the fix.

export const FACE_ERROR_FIXES = {
  INVALID_FACE_OPTIONS: 'correct the option named in this message (see docs/api-face.md)',
  INVALID_FAP_VALUES: 'pass a Float32Array of 69 FAP values indexed by FAP number (createFapValues())',
  UNKNOWN_VISEME_OR_EXPRESSION: 'use a viseme 0-14 (VISEMES) or an expression 0-6 / name (EXPRESSIONS)',
  NO_MORPH_TARGETS: 'pass a glTF scene with morph targets named as ARKit, VRM or Oculus do, or give morphTargetNames',
  FACE_DISPOSED: 'create a new face or binding: this one was disposed',
} as const;

export type FaceErrorCode = keyof typeof FACE_ERROR_FIXES;

export class FaceError extends Error {
  override readonly name = 'FaceError';
  readonly code: FaceErrorCode;

  constructor(code: FaceErrorCode, problem: string) {
    super(`${code}: ${problem}. Fix: ${FACE_ERROR_FIXES[code]}.`);
    this.code = code;
  }
}
