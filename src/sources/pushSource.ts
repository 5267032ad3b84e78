// The push (TTS) source: PCM chunks at any rate are scheduled back to back on the context and analysed as they
// arrive, ahead of their playback; FAP frames are stamped with the context time their audio will play at.
// An utterance is one continuous run of chunks at one rate: a rate change, an underrun (the queue ran dry) or
// `flush()` ends it, and the next chunk starts a new one.
import { SpeechFaceError } from '../errors.ts';
import type { Connection, SourceWiring } from './connection.ts';
import type { PushPlayback } from './pushPlayback.ts';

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
}

/** The playback each connected push source forwards to; module-private, so the public object has no seam. */
const connectedPlayback = new WeakMap<PushSource, PushPlayback>();
const madeByPushSource = new WeakSet<PushSource>();

export function pushSource(): PushSource {
  const source: PushSource = {
    kind: 'push',
    append: (samples, sampleRateHz) => connected(source).append(samples, sampleRateHz),
    flush: () => connected(source).flush(),
    interrupt: () => connected(source).interrupt(),
    get queuedSeconds() {
      return connectedPlayback.get(source)?.queuedSeconds() ?? 0;
    },
  };
  madeByPushSource.add(source);
  return source;
}

function connected(source: PushSource): PushPlayback {
  const playback = connectedPlayback.get(source);
  if (!playback)
    throw new SpeechFaceError(
      'INVALID_STATE',
      'the push source is not connected: call `await speechFace.connect(source)` first',
    );
  return playback;
}

export async function openPushSource(source: PushSource, wiring: SourceWiring): Promise<Connection> {
  if (!madeByPushSource.has(source))
    throw new SpeechFaceError('UNSUPPORTED_INPUT', 'a push source must come from pushSource()');
  // Analysed in the analysis worker (the playback model's: started at the first connect that needs it), else on the
  // main thread.
  const [{ PushPlayback, workerUtterances }, worker] = await Promise.all([
    import('./pushPlayback.ts'),
    wiring.analysis?.(),
  ]);
  const utterances = worker
    ? workerUtterances(worker)
    : (await import('./mainThreadAnalysis.ts')).mainThreadUtterances(await wiring.mainThreadModel());
  const playback = new PushPlayback(wiring.context, wiring.model, wiring.sink, wiring.speech, utterances);
  connectedPlayback.get(source)?.interrupt(); // connected to another SpeechFace before: that one stops
  connectedPlayback.set(source, playback);
  return {
    mode: 'playback',
    release: () => {
      playback.interrupt();
      if (connectedPlayback.get(source) === playback) connectedPlayback.delete(source);
    },
  };
}
