// A small, documented test hook: `window.__speechfaceDemo` mirrors what the page shows, so the browser tests
// (tests/e2e/demo-*.test.ts) can read the face's state without scraping pixels. It is read-only for them and has no
// effect on the demo; a user's page would not have it.
import type { MainFapValues } from './mainFaps.ts';

export type DemoStatus = 'loading' | 'ready' | 'error';
export type DemoSource = 'none' | 'microphone' | 'file' | 'sample';

export interface DemoHistorySample {
  /** Seconds: performance.now() / 1000 for render frames, the AudioContext clock for model frames. */
  time: number;
  /** The composed face's main quantities at that render frame (see mainFaps.ts for units). */
  main: MainFapValues;
  /** Whether the runtime said speech was going on (its speechstart / speechend events). */
  speaking: boolean;
}

export interface SpeechfaceDemoHook {
  status: DemoStatus;
  /** The message shown when `status` is 'error'. */
  error: string | null;
  source: DemoSource;
  /** Loaded model name ('default' / 'paper') and face ('mpeg4' / 'arkit' / 'vrm'); null while loading. */
  model: string | null;
  face: string | null;
  /** Model frames received since the page loaded. */
  modelFrames: number;
  /** The runtime's FAP frame at the last render: time in seconds, values indexed by FAP number (FAP units). */
  lastFrame: { time: number; values: number[] } | null;
  /** The last ~20 s of render frames, oldest first: what the face showed. */
  history: DemoHistorySample[];
  /**
   * The last ~20 s of model frames (the runtime's 'frame' events, every one, however slow the rendering), oldest
   * first; `time` in seconds on the AudioContext clock, `main` from the model's FAPs alone (no expression or idle).
   */
  modelHistory: DemoHistorySample[];
  /** The runtime's speechstart / speechend events of the last ~20 s, AudioContext clock, in time order. */
  speechEvents: { kind: 'speechstart' | 'speechend'; time: number }[];
  /** The mouth's bounding box on the page, CSS pixels, from the projected lip feature points; null when unknown. */
  mouthBox: { x: number; y: number; width: number; height: number } | null;
}

declare global {
  interface Window {
    __speechfaceDemo?: SpeechfaceDemoHook;
  }
}

const HISTORY_SECONDS = 20;

export function createTestHook(): SpeechfaceDemoHook {
  const hook: SpeechfaceDemoHook = {
    status: 'loading',
    error: null,
    source: 'none',
    model: null,
    face: null,
    modelFrames: 0,
    lastFrame: null,
    history: [],
    modelHistory: [],
    speechEvents: [],
    mouthBox: null,
  };
  window.__speechfaceDemo = hook;
  return hook;
}

/** Appends `sample` to `history` and drops what is older than 20 s. */
export function recordHistory(history: DemoHistorySample[], sample: DemoHistorySample): void {
  history.push(sample);
  while (history.length > 0 && sample.time - history[0]!.time > HISTORY_SECONDS) history.shift();
}

export function recordSpeechEvent(hook: SpeechfaceDemoHook, event: SpeechfaceDemoHook['speechEvents'][number]): void {
  hook.speechEvents.push(event);
  while (hook.speechEvents.length > 0 && event.time - hook.speechEvents[0]!.time > HISTORY_SECONDS)
    hook.speechEvents.shift();
}

/**
 * Whether the runtime had said "speech" at `time` (AudioContext clock): the last event at or before it was a
 * speechstart. Events arrive during `update`, possibly after frames of the same instant, hence by time, not order.
 */
export function speakingAt(hook: SpeechfaceDemoHook, time: number): boolean {
  let speaking = false;
  for (const event of hook.speechEvents) {
    if (event.time > time) break;
    speaking = event.kind === 'speechstart';
  }
  return speaking;
}
