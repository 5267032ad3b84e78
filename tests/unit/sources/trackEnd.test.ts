import { describe, expect, it } from 'vitest';
import { watchTrackEnd } from '../../../src/sources/trackEnd.ts';

/** A MediaStreamTrack's readyState and 'ended' event, which is all watchTrackEnd reads. */
class TestTrack extends EventTarget {
  readyState: MediaStreamTrackState = 'live';
}

function streamOf(...tracks: TestTrack[]): MediaStream {
  return { getAudioTracks: () => tracks } as unknown as MediaStream;
}

const waitMs = (ms: number) => new Promise((resolve) => setTimeout(resolve, ms));

describe('watchTrackEnd', () => {
  it("reports the end once every audio track has ended, at the 'ended' event (a device unplugged)", () => {
    const [a, b] = [new TestTrack(), new TestTrack()];
    let ends = 0;
    const stop = watchTrackEnd(streamOf(a, b), () => (ends += 1));
    a.readyState = 'ended';
    a.dispatchEvent(new Event('ended'));
    expect(ends).toBe(0); // b still live
    b.readyState = 'ended';
    b.dispatchEvent(new Event('ended'));
    b.dispatchEvent(new Event('ended'));
    expect(ends).toBe(1);
    stop();
  });

  it('notices tracks stopped without an event (track.stop() fires none) by polling', async () => {
    const track = new TestTrack();
    let ends = 0;
    const stop = watchTrackEnd(streamOf(track), () => (ends += 1));
    track.readyState = 'ended';
    for (let i = 0; i < 40 && ends === 0; i += 1) await waitMs(50);
    expect(ends).toBe(1);
    stop();
  });

  it('reports nothing after it was stopped (the source was disconnected)', async () => {
    const track = new TestTrack();
    let ends = 0;
    watchTrackEnd(streamOf(track), () => (ends += 1))();
    track.readyState = 'ended';
    track.dispatchEvent(new Event('ended'));
    await waitMs(300);
    expect(ends).toBe(0);
  });
});
