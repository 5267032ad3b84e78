// Opening the microphone, with the browser's failures turned into typed errors that say what to do.
import { SpeechFaceError } from '../errors.ts';

export interface MicrophoneOptions {
  /** A device from `navigator.mediaDevices.enumerateDevices()`; default: the system's default input. */
  deviceId?: string;
  /**
   * Extra audio constraints. Default: echo cancellation on (the face should follow the user, not the speakers),
   * noise suppression and auto gain off (they distort the level and spectrum the model was trained on).
   */
  constraints?: MediaTrackConstraints;
}

export async function openMicrophone(options: MicrophoneOptions = {}): Promise<MediaStream> {
  const mediaDevices = (globalThis.navigator as Navigator | undefined)?.mediaDevices;
  if (!mediaDevices?.getUserMedia)
    throw new SpeechFaceError(
      'UNSUPPORTED_INPUT',
      'this page cannot use a microphone: navigator.mediaDevices is missing (pages must be served over https or from localhost)',
    );
  const audio: MediaTrackConstraints = {
    echoCancellation: true,
    noiseSuppression: false,
    autoGainControl: false,
    channelCount: 1,
    ...(options.deviceId ? { deviceId: { exact: options.deviceId } } : {}),
    ...options.constraints,
  };
  try {
    return await mediaDevices.getUserMedia({ audio, video: false });
  } catch (error) {
    const name = (error as { name?: string }).name;
    if (name === 'NotAllowedError' || name === 'SecurityError' || name === 'PermissionDeniedError')
      throw new SpeechFaceError('MICROPHONE_PERMISSION_DENIED', `microphone access was refused (${name})`, {
        cause: error,
      });
    if (name === 'NotFoundError' || name === 'OverconstrainedError' || name === 'DevicesNotFoundError')
      throw new SpeechFaceError(
        'NO_INPUT_DEVICE',
        `no microphone matches${options.deviceId ? ` device "${options.deviceId}"` : ''} (${name})`,
        { cause: error },
      );
    if (name === 'NotReadableError' || name === 'AbortError')
      throw new SpeechFaceError('NO_INPUT_DEVICE', `the microphone is busy or failed to start (${name})`, {
        cause: error,
      });
    throw new SpeechFaceError('UNSUPPORTED_INPUT', `getUserMedia failed: ${String(error)}`, { cause: error });
  }
}
