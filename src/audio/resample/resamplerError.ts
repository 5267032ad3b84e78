/** Why a resampler could not be built or used; `code` is stable, the message says how to fix it. */
export const RESAMPLER_ERROR_CODES = {
  unsupportedRate: 'unsupported-rate',
  outputTooSmall: 'output-too-small',
  streamEnded: 'stream-ended',
} as const;

export type ResamplerErrorCode = (typeof RESAMPLER_ERROR_CODES)[keyof typeof RESAMPLER_ERROR_CODES];

export class ResamplerError extends Error {
  readonly code: ResamplerErrorCode;

  constructor(code: ResamplerErrorCode, message: string) {
    super(message);
    this.name = 'ResamplerError';
    this.code = code;
  }
}
