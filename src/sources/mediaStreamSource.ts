// A MediaStream with an audio track (WebRTC, a screen capture, another page's audio): captured live.
import { SpeechFaceError } from '../errors.ts';
import type { Connection, SourceWiring } from './connection.ts';
import { openLiveStream } from './liveStream.ts';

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

export function openMediaStreamSource(source: MediaStreamSource, wiring: SourceWiring): Promise<Connection> {
  // A stream's owner ending it is its normal end, not a fault.
  return openLiveStream(source.stream, wiring, () => wiring.sink.sourceEnded());
}
