// The sources a SpeechFace can connect: small descriptors made by `microphoneSource()`, `mediaStreamSource()`,
// `mediaElementSource()`, `bufferSource()` and `pushSource()`, each opened by its own module. Live sources are
// captured by the AudioWorklet; playback sources are analysed ahead and played by the library, in sync.
import { SpeechFaceError } from '../errors.ts';
import type { ModelKind } from '../inference/modelChoice.ts';
import { openBufferSource, type SoundBufferSource } from './bufferSource.ts';
import type { Connection, SourceWiring } from './connection.ts';
import type { MediaElementSource } from './mediaElementSource.ts';
import type { MediaStreamSource } from './mediaStreamSource.ts';
import type { MicrophoneSource } from './microphoneSource.ts';
import { openPushSource, type PushSource } from './pushSource.ts';

export type SpeechSource = MicrophoneSource | MediaStreamSource | MediaElementSource | SoundBufferSource | PushSource;

/**
 * The kind of model a source is analysed with: `live` for what is analysed as it is heard (microphone, MediaStream,
 * media element), `playback` for what the library has before it plays it (bufferSource, pushSource). An unknown
 * source is `live` here; `openSource` rejects it.
 */
export function modelKindOf(source: SpeechSource): ModelKind {
  const kind = (source as { kind?: unknown } | undefined)?.kind;
  return kind === 'buffer' || kind === 'push' ? 'playback' : 'live';
}

/**
 * Opens `source` with `wiring`: the one place where a source kind is matched to its module. The live sources' openers
 * are a chunk of their own (liveOpeners.ts), loaded at the first live connect.
 */
export async function openSource(source: SpeechSource, wiring: SourceWiring): Promise<Connection> {
  switch (source?.kind) {
    case 'microphone':
      return (await import('./liveOpeners.ts')).openMicrophoneSource(source, wiring);
    case 'media-stream':
      return (await import('./liveOpeners.ts')).openMediaStreamSource(source, wiring);
    case 'media-element':
      return (await import('./liveOpeners.ts')).openMediaElementSource(source, wiring);
    case 'buffer':
      return openBufferSource(source, wiring);
    case 'push':
      return openPushSource(source, wiring);
    default:
      throw new SpeechFaceError(
        'UNSUPPORTED_INPUT',
        `unknown source ${JSON.stringify((source as { kind?: unknown } | undefined)?.kind)}: make one with ` +
          'microphoneSource(), mediaStreamSource(), mediaElementSource(), bufferSource() or pushSource()',
      );
  }
}
