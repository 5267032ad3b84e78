// A MediaStream with an audio track (WebRTC, a screen capture, another page's audio): captured live (opened by
// liveOpeners.ts, a chunk of its own).
import { SpeechFaceError } from '../errors.ts';

export interface MediaStreamSource {
  readonly kind: 'media-stream';
  readonly stream: MediaStream;
}

/** Throws UNSUPPORTED_INPUT unless `stream` is a MediaStream with an audio track. */
export function mediaStreamSource(stream: MediaStream): MediaStreamSource {
  if (typeof stream?.getAudioTracks !== 'function')
    throw new SpeechFaceError('UNSUPPORTED_INPUT', 'mediaStreamSource needs a MediaStream');
  if (stream.getAudioTracks().length === 0)
    throw new SpeechFaceError(
      'UNSUPPORTED_INPUT',
      'the MediaStream has no audio track (add one, or pass another stream)',
    );
  return { kind: 'media-stream', stream };
}
