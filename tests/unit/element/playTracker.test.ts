import { afterEach, describe, expect, it, vi } from 'vitest';
import { PlayTracker } from '../../../src/element/playTracker.ts';

afterEach(() => {
  vi.useRealTimers();
});

/** Whether `promise` has settled, and to what, after the pending microtasks. */
async function settled(promise: Promise<boolean>): Promise<boolean | 'pending'> {
  return Promise.race([promise, new Promise<'pending'>((resolve) => setTimeout(() => resolve('pending'), 0))]);
}

describe('PlayTracker', () => {
  it("settles true when the sound ends after its speech's end", async () => {
    const tracker = new PlayTracker();
    const played = tracker.begin();
    tracker.speechStarted();
    tracker.speechEnded();
    expect(await settled(played)).toBe('pending');
    tracker.sourceEnded();
    expect(await settled(played)).toBe(true);
  });

  it("waits for 'speechend' when the sound ends inside speech", async () => {
    const tracker = new PlayTracker();
    const played = tracker.begin();
    tracker.speechStarted();
    tracker.sourceEnded();
    expect(await settled(played)).toBe('pending');
    tracker.speechEnded();
    expect(await settled(played)).toBe(true);
  });

  it("settles true after a grace period when 'speechend' never comes", async () => {
    vi.useFakeTimers();
    const tracker = new PlayTracker();
    const played = tracker.begin();
    tracker.speechStarted();
    tracker.sourceEnded();
    vi.advanceTimersByTime(1000);
    vi.useRealTimers();
    expect(await settled(played)).toBe(true);
  });

  it('settles the earlier play false when another begins or it is stopped', async () => {
    const tracker = new PlayTracker();
    const first = tracker.begin();
    const second = tracker.begin();
    expect(await settled(first)).toBe(false);
    expect(tracker.isCurrent(second)).toBe(true);
    tracker.settle(false);
    expect(await settled(second)).toBe(false);
    tracker.sourceEnded(); // nothing to settle: no error
  });
});
