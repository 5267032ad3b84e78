// A small, documented test hook: `window.__speechfaceDemo` mirrors what the page shows, so the browser tests
// (tests/e2e/demo-*.test.ts) can read the face's state without scraping pixels. It is read-only for them and has no
// effect on the demo; a user's page would not have it.
import type { MainFapValues } from './mainFaps.ts';

export type DemoStatus = 'loading' | 'ready' | 'error';
export type DemoSource = 'none' | 'microphone' | 'file' | 'sample';

export interface DemoHistorySample {
  /** Seconds, performance.now() / 1000. */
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
  /** The last ~20 s of render frames, oldest first. */
  history: DemoHistorySample[];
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
    mouthBox: null,
  };
  window.__speechfaceDemo = hook;
  return hook;
}

export function recordHistory(hook: SpeechfaceDemoHook, sample: DemoHistorySample): void {
  hook.history.push(sample);
  while (hook.history.length > 0 && sample.time - hook.history[0]!.time > HISTORY_SECONDS) hook.history.shift();
}
