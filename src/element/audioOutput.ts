// The element's own AudioContext, with a gain stage in front of the speakers so that `muted` silences the sound
// while the face (and the context's clock, which the face follows) goes on.
//
// SpeechFace's sources play into `context.destination`; the element gives its context an own `destination`
// property (shadowing the prototype's getter) that is the gain node, so every source plays through it. A
// `destination` option of SpeechFace would do this without the shadowing; until it exists, this module is the
// only place that knows.

export interface ElementAudio {
  readonly context: AudioContext;
  setMuted(muted: boolean): void;
  close(): Promise<void>;
}

export function createElementAudio(muted: boolean): ElementAudio {
  const context = new AudioContext({ latencyHint: 'interactive' });
  const speakers = context.destination;
  const gain = context.createGain();
  gain.gain.value = muted ? 0 : 1;
  gain.connect(speakers);
  Object.defineProperty(context, 'destination', { value: gain, configurable: true });
  return {
    context,
    setMuted: (next) => gain.gain.setValueAtTime(next ? 0 : 1, context.currentTime),
    close: () => (context.state === 'closed' ? Promise.resolve() : context.close().catch(() => undefined)),
  };
}
