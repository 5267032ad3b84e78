// Where sources deliver what they compute: model frames and speech transitions on the AudioContext clock,
// and measurements for `SpeechFace.latency`. Implemented by SpeechFace.
import type { ModelFrame } from '../inference/fapStream.ts';
import type { SpeechEvent } from '../audio/speechActivity.ts';

export interface FrameSink {
  addFrames(frames: readonly ModelFrame[]): void;
  addSpeechEvents(events: readonly SpeechEvent[]): void;
  /** Forget frames and events at or after `time` (seconds, context clock): an interrupt. */
  truncateFrom(time: number): void;
  /**
   * A live measurement: `processingSeconds` from a chunk's arrival to its frames, `frameDelaySeconds` from the
   * newest frame's time to the moment it was ready (context clock).
   */
  reportTiming(processingSeconds: number, frameDelaySeconds: number | undefined): void;
  reportError(error: unknown): void;
  /** The source ended: a playback source played out, or a live stream's tracks ended (SpeechFace disconnects it). */
  sourceEnded(): void;
}
