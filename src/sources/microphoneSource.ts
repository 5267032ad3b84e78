// The microphone: getUserMedia (audio/microphone.ts turns its failures into typed errors), then the live capture.
import { openMicrophone, type MicrophoneOptions } from '../audio/microphone.ts';
import { SpeechFaceError } from '../errors.ts';
import type { Connection, SourceWiring } from './connection.ts';
import { openLiveStream } from './liveStream.ts';

export interface MicrophoneSource {
  readonly kind: 'microphone';
  readonly options: MicrophoneOptions;
}

/** The user's microphone (asked for at `connect`); live, not played back. */
export function microphoneSource(options: MicrophoneOptions = {}): MicrophoneSource {
  return { kind: 'microphone', options };
}

export async function openMicrophoneSource(source: MicrophoneSource, wiring: SourceWiring): Promise<Connection> {
  const stream = await openMicrophone(source.options);
  const stopTracks = (): void => {
    for (const track of stream.getTracks()) track.stop();
  };
  try {
    // The microphone going away is a fault (an 'error'), then the source's end.
    const connection = await openLiveStream(stream, wiring, () => {
      wiring.sink.reportError(
        new SpeechFaceError('NO_INPUT_DEVICE', 'the microphone stopped (unplugged, or its permission was revoked)'),
      );
      wiring.sink.sourceEnded();
    });
    // This source opened the stream, so releasing it also stops its tracks (the browser's recording indicator).
    return {
      ...connection,
      release: () => {
        connection.release();
        stopTracks();
      },
    };
  } catch (error) {
    stopTracks();
    throw error;
  }
}
