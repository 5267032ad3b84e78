// An <audio> or <video> element: captured live, and its sound delayed by the live path's latency so that the face
// shown is in sync with what is heard (opened by liveOpeners.ts, a chunk of its own).
import { SpeechFaceError } from '../errors.ts';

export interface MediaElementSource {
  readonly kind: 'media-element';
  readonly element: HTMLMediaElement;
  /**
   * Delay the element's sound by the runtime's latency so that the face is in sync with it (default true);
   * false plays it undelayed and the face lags by `latency.totalSeconds`.
   */
  readonly syncDelay: boolean;
}

export function mediaElementSource(
  element: HTMLMediaElement,
  options: { syncDelay?: boolean } = {},
): MediaElementSource {
  if (typeof element?.play !== 'function')
    throw new SpeechFaceError('UNSUPPORTED_INPUT', 'mediaElementSource needs an <audio> or <video> element');
  return { kind: 'media-element', element, syncDelay: options.syncDelay ?? true };
}
