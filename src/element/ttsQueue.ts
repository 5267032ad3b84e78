// `el.tts`: a TTS feed over the runtime's push source. The first `append` after anything else (a `speak`, the
// microphone, `stop`) connects a fresh push source; later ones queue behind it.
import type { PushSource } from '../sources/pushSource.ts';

export interface ElementTts {
  /** Appends mono samples in [−1, 1] at `sampleRateHz` (8000-96000); resolves once analysed and scheduled. */
  append(samples: Float32Array, sampleRateHz: number): Promise<void>;
  /** Ends the utterance: its last frames are computed; the next append starts a new one. */
  flush(): Promise<void>;
  /** Stops at once and forgets everything queued. */
  interrupt(): void;
  /** Seconds of audio queued ahead of what is heard (0 when not connected). */
  readonly queuedSeconds: number;
}

/**
 * `connectPush()` returns the push source that is connected now, connecting one first if none is;
 * `connectedPush()` the connected one, or undefined.
 */
export function createElementTts(
  connectPush: () => Promise<PushSource>,
  connectedPush: () => PushSource | undefined,
): ElementTts {
  return {
    append: async (samples, sampleRateHz) => (await connectPush()).append(samples, sampleRateHz),
    flush: async () => {
      await connectedPush()?.flush();
    },
    interrupt: () => connectedPush()?.interrupt(),
    get queuedSeconds() {
      return connectedPush()?.queuedSeconds ?? 0;
    },
  };
}
