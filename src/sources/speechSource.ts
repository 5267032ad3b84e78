// The sources a SpeechFace can connect: small descriptors, opened by `SpeechFace.connect`. Live sources are
// captured by the AudioWorklet; playback sources are analysed ahead and played by the library, in sync.
import { SpeechFaceError } from '../errors.ts';
import type { MicrophoneOptions } from './microphone.ts';

export interface MicrophoneSource {
  readonly kind: 'microphone';
  readonly options: MicrophoneOptions;
}

export interface MediaStreamSource {
  readonly kind: 'media-stream';
  readonly stream: MediaStream;
}

export interface MediaElementSource {
  readonly kind: 'media-element';
  readonly element: HTMLMediaElement;
  /**
   * Delay the element's sound by the runtime's latency so that the face is in sync with it (default true);
   * false plays it undelayed and the face lags by `latency.totalSeconds`.
   */
  readonly syncDelay: boolean;
}

export type BufferAudio = AudioBuffer | ArrayBuffer | Blob | string | URL;

export interface BufferSource {
  readonly kind: 'buffer';
  readonly audio: BufferAudio;
  /** Seconds between the end of the analysis and the start of playback (scheduling headroom). */
  readonly startDelaySeconds: number;
}

/** A TTS feed: append PCM chunks as they are synthesised; they play back to back, analysed ahead of playback. */
export interface PushSource {
  readonly kind: 'push';
  /**
   * Appends mono samples in [−1, 1] at `sampleRateHz` (8000-96000; may change between utterances). Resolves once
   * the chunk is analysed and scheduled. Throws INVALID_STATE if the source is not connected.
   */
  append(samples: Float32Array, sampleRateHz: number): Promise<void>;
  /** End of an utterance: the last frames are computed; the next append starts a new utterance. */
  flush(): Promise<void>;
  /** Stops playback now and forgets everything queued. */
  interrupt(): void;
  /** Seconds of audio queued ahead of what is being heard. */
  readonly queuedSeconds: number;
  /** @internal set by SpeechFace.connect */
  bind(target: PushTarget | undefined): void;
}

/** @internal What a connected push source forwards to. */
export interface PushTarget {
  append(samples: Float32Array, sampleRateHz: number): Promise<void>;
  flush(): Promise<void>;
  interrupt(): void;
  queuedSeconds(): number;
}

export type SpeechSource = MicrophoneSource | MediaStreamSource | MediaElementSource | BufferSource | PushSource;

export function microphoneSource(options: MicrophoneOptions = {}): MicrophoneSource {
  return { kind: 'microphone', options };
}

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

export function mediaElementSource(
  element: HTMLMediaElement,
  options: { syncDelay?: boolean } = {},
): MediaElementSource {
  if (typeof element?.play !== 'function')
    throw new SpeechFaceError('UNSUPPORTED_INPUT', 'mediaElementSource needs an <audio> or <video> element');
  return { kind: 'media-element', element, syncDelay: options.syncDelay ?? true };
}

export function bufferSource(audio: BufferAudio, options: { startDelaySeconds?: number } = {}): BufferSource {
  const startDelaySeconds = options.startDelaySeconds ?? 0.05;
  if (!(startDelaySeconds >= 0 && startDelaySeconds <= 10))
    throw new SpeechFaceError('INVALID_OPTIONS', `startDelaySeconds must be 0-10 s, got ${startDelaySeconds}`);
  return { kind: 'buffer', audio, startDelaySeconds };
}

export function pushSource(): PushSource {
  let target: PushTarget | undefined;
  const connected = (): PushTarget => {
    if (!target)
      throw new SpeechFaceError(
        'INVALID_STATE',
        'the push source is not connected: call `await speechFace.connect(source)` first',
      );
    return target;
  };
  return {
    kind: 'push',
    append: (samples, sampleRateHz) => connected().append(samples, sampleRateHz),
    flush: () => connected().flush(),
    interrupt: () => connected().interrupt(),
    get queuedSeconds() {
      return target?.queuedSeconds() ?? 0;
    },
    bind(next) {
      target = next;
    },
  };
}
