// How the live sources open (microphone, MediaStream, media element): a chunk of its own, imported by openSource
// (speechSource.ts) at the first connect of a live source, with the live capture it starts (the worklet, or the
// track read in the analysis Worker) and the resampler design; a page that only plays recordings or TTS never
// loads it. The descriptors (`microphoneSource()`, …) stay in their own modules.
import { openMicrophone } from '../audio/microphone.ts';
import { SpeechFaceError } from '../errors.ts';
import type { Connection, SourceWiring } from './connection.ts';
import { LiveCapture, liveAlgorithmicSeconds } from './liveCapture.ts';
import { openLiveStream } from './liveStream.ts';
import type { MediaElementSource } from './mediaElementSource.ts';
import type { MediaStreamSource } from './mediaStreamSource.ts';
import type { MicrophoneSource } from './microphoneSource.ts';

export async function openMicrophoneSource(source: MicrophoneSource, wiring: SourceWiring): Promise<Connection> {
  const stream = await openMicrophone(source.options);
  const stopTracks = (): void => {
    for (const track of stream.getTracks()) track.stop();
  };
  try {
    // The microphone going away is a fault (an 'error'), then the source's end.
    const connection = await openLiveStream(
      stream,
      wiring,
      () => {
        wiring.sink.reportError(
          new SpeechFaceError('NO_INPUT_DEVICE', 'the microphone stopped (unplugged, or its permission was revoked)'),
        );
        wiring.sink.sourceEnded();
      },
      true,
    );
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

export function openMediaStreamSource(source: MediaStreamSource, wiring: SourceWiring): Promise<Connection> {
  // A stream's owner ending it is its normal end, not a fault. A page's own stream goes through the capture worklet:
  // read as a track (a Web Audio MediaStreamAudioDestinationNode's, `npm run bench`, 2026-12-21), the face lagged the
  // sound about 150 ms more than through the worklet (best lag 205 against 55 ms); the microphone's track does not.
  return openLiveStream(source.stream, wiring, () => wiring.sink.sourceEnded(), false);
}

/** Seconds of processing budget added to the sync delay beyond the live path's algorithmic latency. */
const SYNC_PROCESSING_BUDGET_SECONDS = 0.05;

export async function openMediaElementSource(source: MediaElementSource, wiring: SourceWiring): Promise<Connection> {
  const { context } = wiring;
  const input = mediaElementNode(context, source.element);
  const capture = await LiveCapture.start(input, wiring);
  const algorithmicSeconds = liveAlgorithmicSeconds(wiring.model, context.sampleRate);
  const delaySeconds = source.syncDelay ? algorithmicSeconds + SYNC_PROCESSING_BUDGET_SECONDS : undefined;
  const delay = context.createDelay(Math.max(1, (delaySeconds ?? 0) + 0.1));
  delay.delayTime.value = delaySeconds ?? 0;
  input.connect(delay).connect(context.destination);
  return {
    mode: 'live',
    algorithmicSeconds,
    capture,
    displayDelaySeconds: delaySeconds,
    release: () => {
      capture.stop();
      input.disconnect(delay);
      delay.disconnect();
      input.connect(context.destination); // the element stays audible after disconnect
    },
  };
}

const elementNodes = new WeakMap<HTMLMediaElement, { context: AudioContext; node: MediaElementAudioSourceNode }>();

/** A media element can feed one MediaElementAudioSourceNode ever: reuse it across connects. */
function mediaElementNode(context: AudioContext, element: HTMLMediaElement): MediaElementAudioSourceNode {
  const known = elementNodes.get(element);
  if (known && known.context === context) {
    known.node.disconnect();
    return known.node;
  }
  if (known)
    throw new SpeechFaceError('UNSUPPORTED_INPUT', 'this media element is already bound to another AudioContext');
  const node = context.createMediaElementSource(element);
  elementNodes.set(element, { context, node });
  return node;
}
