// A MediaStream captured live: the one path the microphone and a page's own stream share.
import type { Connection, SourceWiring } from './connection.ts';
import { LiveCapture, liveAlgorithmicSeconds } from './liveCapture.ts';
import { startTrackCapture } from './trackCapture.ts';
import { watchTrackEnd } from './trackEnd.ts';

/**
 * Starts the live capture of `stream` (with `readTrack`, its track read in the Worker where the browser can,
 * trackCapture.ts; else the capture worklet) and watches its audio tracks end (`onTrackEnd`, once). The connection's
 * `release()` stops watching and capturing; the tracks themselves stay with whoever opened the stream.
 */
export async function openLiveStream(
  stream: MediaStream,
  wiring: SourceWiring,
  onTrackEnd: () => void,
  readTrack: boolean,
): Promise<Connection> {
  const track = readTrack ? await startTrackCapture(stream, wiring) : undefined;
  const capture = track ?? (await LiveCapture.start(wiring.context.createMediaStreamSource(stream), wiring));
  const stopWatching = watchTrackEnd(stream, onTrackEnd);
  return {
    mode: 'live',
    algorithmicSeconds: track?.algorithmicSeconds ?? liveAlgorithmicSeconds(wiring.model, wiring.context.sampleRate),
    capture,
    displayDelaySeconds: undefined,
    release: () => {
      stopWatching();
      capture.stop();
    },
  };
}
