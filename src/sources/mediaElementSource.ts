// An <audio> or <video> element: captured live, and its sound delayed by the live path's latency so that the face
// shown is in sync with what is heard.
import { SpeechFaceError } from '../errors.ts';
import type { Connection, SourceWiring } from './connection.ts';
import { LiveCapture } from './liveCapture.ts';

export interface MediaElementSource {
  readonly kind: 'media-element';
  readonly element: HTMLMediaElement;
  /**
   * Delay the element's sound by the runtime's latency so that the face is in sync with it (default true);
   * false plays it undelayed and the face lags by `latency.totalSeconds`.
   */
  readonly syncDelay: boolean;
}

/** Seconds of processing budget added to the sync delay beyond the live path's algorithmic latency. */
const SYNC_PROCESSING_BUDGET_SECONDS = 0.05;

export function mediaElementSource(
  element: HTMLMediaElement,
  options: { syncDelay?: boolean } = {},
): MediaElementSource {
  if (typeof element?.play !== 'function')
    throw new SpeechFaceError('UNSUPPORTED_INPUT', 'mediaElementSource needs an <audio> or <video> element');
  return { kind: 'media-element', element, syncDelay: options.syncDelay ?? true };
}

export async function openMediaElementSource(source: MediaElementSource, wiring: SourceWiring): Promise<Connection> {
  const { context } = wiring;
  const input = mediaElementNode(context, source.element);
  const capture = await LiveCapture.start(input, wiring);
  const delaySeconds = source.syncDelay ? wiring.liveAlgorithmicSeconds() + SYNC_PROCESSING_BUDGET_SECONDS : undefined;
  const delay = context.createDelay(Math.max(1, (delaySeconds ?? 0) + 0.1));
  delay.delayTime.value = delaySeconds ?? 0;
  input.connect(delay).connect(context.destination);
  return {
    mode: 'live',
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
