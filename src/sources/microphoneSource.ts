// The microphone: getUserMedia (audio/microphone.ts turns its failures into typed errors), then the live capture
// (opened by liveOpeners.ts, a chunk of its own).
import type { MicrophoneOptions } from '../audio/microphone.ts';

export interface MicrophoneSource {
  readonly kind: 'microphone';
  readonly options: MicrophoneOptions;
}

/** The user's microphone (asked for at `connect`); live, not played back. */
export function microphoneSource(options: MicrophoneOptions = {}): MicrophoneSource {
  return { kind: 'microphone', options };
}
