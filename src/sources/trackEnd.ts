// A live stream's end: its audio tracks 'ended' (a device unplugged, a permission revoked) or all of them stopped
// (`track.stop()` fires no event, so their readyState is also polled).

/** How often a stream's tracks are polled for a stop that fired no event, ms. */
const POLL_INTERVAL_MS = 250;

/** Calls `onEnd` once, when every audio track of `stream` has ended; returns the function that stops watching. */
export function watchTrackEnd(stream: MediaStream, onEnd: () => void): () => void {
  const tracks = stream.getAudioTracks();
  let watching = true;
  const check = (): void => {
    if (!watching || !tracks.every((track) => track.readyState === 'ended')) return;
    stop();
    onEnd();
  };
  for (const track of tracks) track.addEventListener('ended', check);
  const timer = setInterval(check, POLL_INTERVAL_MS);
  const stop = (): void => {
    watching = false;
    clearInterval(timer);
    for (const track of tracks) track.removeEventListener('ended', check);
  };
  return stop;
}
