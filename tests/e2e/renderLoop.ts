// A render loop for the runtime's browser-test page, imported by the page itself (the dev server serves it: in
// page.evaluate, `window.renderLoop`, see runtimeTestPage.ts): requestAnimationFrame ticks that call `speech.update` as an app
// does and record what each tick showed, until a condition holds. Every loop has a tick limit, so a runtime that
// never reaches the condition ends the loop and lets the test's assertions say what is missing.

import type { SpeechSource } from '../../src/sources/index.ts';
import type { SpeechFace } from '../../src/speechface.ts';

/** What the loop needs of a SpeechFace (the page's own instance). */
export interface UpdatingFace {
  update(deltaTime: number): { time: number; values: Float32Array };
  readonly state: string;
  readonly context: BaseAudioContext;
}

/** One rendered frame. */
export interface RenderTick {
  /** The context's clock when the tick ran, s. */
  contextTime: number;
  /** The instant the face showed (`update().time`), context seconds. */
  displayTime: number;
  /** FAP 3 (open jaw) shown, FAP units. */
  jaw: number;
  /** `speech.state` after the update. */
  state: string;
}

export interface RenderOptions {
  /** Stop after the tick for which this returns true. */
  until: (tick: RenderTick, ticks: readonly RenderTick[]) => boolean;
  /** Stop after this many ticks whatever happens (a guard; at 60 Hz, 600 ticks are 10 s). */
  maxTicks: number;
  /** Seconds passed to `update` per tick; default: the measured time since the previous tick. */
  deltaTime?: number;
  /** Called after each tick's update (e.g. to suspend the context at a chosen moment). */
  onTick?: (tick: RenderTick, index: number) => void;
}

/** Runs animation frames until `until` holds or `maxTicks` ran; resolves with every tick. */
export function renderFrames(speech: UpdatingFace, options: RenderOptions): Promise<RenderTick[]> {
  const ticks: RenderTick[] = [];
  return new Promise((resolve, reject) => {
    let last = performance.now();
    const tick = (): void => {
      try {
        const now = performance.now();
        const shown = speech.update(options.deltaTime ?? (now - last) / 1000);
        last = now;
        const record: RenderTick = {
          contextTime: speech.context.currentTime,
          displayTime: shown.time,
          jaw: shown.values[3] ?? NaN,
          state: speech.state,
        };
        ticks.push(record);
        options.onTick?.(record, ticks.length - 1);
        if (options.until(record, ticks) || ticks.length >= options.maxTicks) resolve(ticks);
        else requestAnimationFrame(tick);
      } catch (error) {
        reject(error instanceof Error ? error : new Error(String(error)));
      }
    };
    requestAnimationFrame(tick);
  });
}

/**
 * A mono AudioBuffer of `pattern` ([seconds, amplitude] pairs played in order): a 500 Hz square wave at each
 * amplitude (0: digital silence). The energy→jaw test model opens the jaw to ~400 at amplitude 0.5 and keeps it
 * at ~0 in silence, so the face's state at any instant says which part of the buffer it shows.
 */
export function squareBursts(context: BaseAudioContext, pattern: readonly [number, number][]): AudioBuffer {
  const rateHz = context.sampleRate;
  const total = pattern.reduce((sum, [seconds]) => sum + Math.round(seconds * rateHz), 0);
  const buffer = context.createBuffer(1, total, rateHz);
  const samples = buffer.getChannelData(0);
  const halfPeriod = rateHz / 1000; // samples per half period of 500 Hz
  let offset = 0;
  for (const [seconds, amplitude] of pattern) {
    const count = Math.round(seconds * rateHz);
    for (let i = 0; i < count; i += 1) samples[offset + i] = Math.floor(i / halfPeriod) % 2 ? -amplitude : amplitude;
    offset += count;
  }
  return buffer;
}

/** Resolves after `milliseconds` of page time (a timer: throttled in a hidden tab, which is what some tests want). */
export function pause(milliseconds: number): Promise<void> {
  return new Promise((resolve) => setTimeout(resolve, milliseconds));
}

/** Connects `source` (a buffer) and renders until its 'sourceend' (or `maxTicks`); resolves with every tick. */
export async function playToEnd(speech: SpeechFace, source: SpeechSource, maxTicks = 1200): Promise<RenderTick[]> {
  let ended = false;
  const stop = speech.on('sourceend', () => (ended = true));
  await speech.connect(source);
  const ticks = await renderFrames(speech, { until: () => ended, maxTicks });
  stop();
  return ticks;
}

/** Plays a 1 s burst (amplitude 0.5) through a bufferSource to its end: the largest jaw shown, FAP units. */
export async function maxJawOfBurst(speech: SpeechFace): Promise<number> {
  const { bufferSource } = window.speechface;
  const ticks = await playToEnd(speech, bufferSource(squareBursts(speech.context, [[1, 0.5]])));
  return Math.max(...ticks.map((tick) => tick.jaw));
}

/**
 * Keeps every MediaStream that `getUserMedia` opens from now on (the library opens the microphone itself), so a
 * test can end its track as a device removal does; `restore()` puts the browser's function back.
 */
export function recordOpenedStreams(): { streams: MediaStream[]; restore(): void } {
  const mediaDevices = navigator.mediaDevices;
  const getUserMedia = mediaDevices.getUserMedia.bind(mediaDevices);
  const streams: MediaStream[] = [];
  mediaDevices.getUserMedia = async (constraints) => {
    const stream = await getUserMedia(constraints);
    streams.push(stream);
    return stream;
  };
  return { streams, restore: () => void (mediaDevices.getUserMedia = getUserMedia) };
}

/**
 * Counts the AudioWorkletNodes constructed from now on (the capture worklet's, when the library takes that path);
 * `restore()` puts the browser's constructor back.
 */
export function countAudioWorkletNodes(): { count(): number; restore(): void } {
  const Original = window.AudioWorkletNode;
  let nodes = 0;
  window.AudioWorkletNode = class extends Original {
    constructor(...args: ConstructorParameters<typeof AudioWorkletNode>) {
      super(...args);
      nodes += 1;
    }
  };
  return { count: () => nodes, restore: () => void (window.AudioWorkletNode = Original) };
}
