import { afterEach, describe, expect, it, vi } from 'vitest';
import { createElementAudio } from '../../../src/element/audioOutput.ts';

/** The part of an AudioContext the element's output uses, recording gain changes and connections. */
class FakeContext {
  static last: FakeContext;
  state = 'running';
  currentTime = 2.5;
  readonly speakers = { name: 'speakers' };
  readonly gainNode = {
    gain: { value: 1, setValueAtTime: vi.fn((value: number) => (this.gainNode.gain.value = value)) },
    connect: vi.fn(),
  };
  constructor() {
    FakeContext.last = this;
  }
  get destination(): object {
    return this.speakers;
  }
  createGain(): object {
    return this.gainNode;
  }
  close = vi.fn(async () => void (this.state = 'closed'));
}

afterEach(() => {
  vi.unstubAllGlobals();
});

describe("the element's audio output", () => {
  it('sends every source through a gain stage in front of the speakers', () => {
    vi.stubGlobal('AudioContext', FakeContext);
    const audio = createElementAudio(false);
    const fake = FakeContext.last;
    expect(audio.context.destination).toBe(fake.gainNode);
    expect(fake.gainNode.connect).toHaveBeenCalledWith(fake.speakers);
    expect(fake.gainNode.gain.value).toBe(1);
  });

  it('is silent when muted and audible again when unmuted, at the context time', () => {
    vi.stubGlobal('AudioContext', FakeContext);
    const audio = createElementAudio(true);
    const gain = FakeContext.last.gainNode.gain;
    expect(gain.value).toBe(0);
    audio.setMuted(false);
    expect(gain.setValueAtTime).toHaveBeenLastCalledWith(1, 2.5);
    audio.setMuted(true);
    expect(gain.value).toBe(0);
  });

  it('closes its context once', async () => {
    vi.stubGlobal('AudioContext', FakeContext);
    const audio = createElementAudio(false);
    await audio.close();
    await audio.close();
    expect(FakeContext.last.close).toHaveBeenCalledTimes(1);
  });
});
