// Driving the demo page in the browser tests: wait until it is ready, read its test hook (demo/testHook.ts).
import { afterAll, beforeAll } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import type { DemoHistorySample, DemoSource, SpeechfaceDemoHook } from '../../demo/testHook.ts';
import { launchChromium, startDemoServer, type LaunchOptions } from './browser.ts';

export interface DemoSession {
  /** The demo's URL on its Vite dev server. */
  readonly url: string;
  readonly browser: BrowserContext;
}

/** In a `describe`: starts the demo's dev server and a Chromium before its tests, stops both after them. */
export function useDemoSession(launch: LaunchOptions = {}): DemoSession {
  let server: ViteDevServer | undefined;
  let close: (() => Promise<void>) | undefined;
  const session = { url: '', browser: undefined as unknown as BrowserContext };
  beforeAll(async () => {
    ({ server, url: session.url } = await startDemoServer());
    ({ browser: session.browser, close } = await launchChromium(launch));
  });
  afterAll(async () => {
    await close?.();
    await server?.close();
  });
  return session;
}

/** Waits until the demo has its face and its model (or fails with the page's own error message). */
export async function waitForDemoReady(page: Page, timeoutMs = 90_000): Promise<void> {
  await page.waitForFunction(() => (window.__speechfaceDemo?.status ?? 'loading') !== 'loading', undefined, {
    timeout: timeoutMs,
  });
  const hook = await readHook(page);
  if (hook.status !== 'ready') throw new Error(`the demo did not start: ${hook.error}`);
}

export function readHook(page: Page): Promise<SpeechfaceDemoHook> {
  return page.evaluate(() => {
    const hook = window.__speechfaceDemo;
    if (!hook) throw new Error('the demo has no window.__speechfaceDemo');
    return JSON.parse(JSON.stringify(hook)) as SpeechfaceDemoHook;
  });
}

/** The render frames recorded since `sinceSeconds` (performance.now() / 1000 on the page). */
export async function historySince(page: Page, sinceSeconds: number): Promise<DemoHistorySample[]> {
  const hook = await readHook(page);
  return hook.history.filter((sample) => sample.time >= sinceSeconds);
}

/** The page's clock for render frames: performance.now() / 1000. */
export function pageSeconds(page: Page): Promise<number> {
  return page.evaluate(() => performance.now() / 1000);
}

/** The model frames (every one, AudioContext clock) received since the call that returned `sinceFrames`. */
export async function modelFramesSince(page: Page, sinceFrames: number): Promise<DemoHistorySample[]> {
  const hook = await readHook(page);
  const fresh = hook.modelFrames - sinceFrames;
  return fresh > 0 ? hook.modelHistory.slice(-fresh) : [];
}

/** Waits until the mouth opening (FAP 3 − 4 − 5) exceeds `threshold` at a render frame. */
export async function waitForMouthOpening(page: Page, threshold: number, timeoutMs = 30_000): Promise<void> {
  await page.waitForFunction(
    (limit) => {
      const last = window.__speechfaceDemo?.history.at(-1);
      return last !== undefined && last.main.mouthOpening > limit;
    },
    threshold,
    { timeout: timeoutMs, polling: 20 },
  );
}

export interface Pixels {
  /** RGBA, [height, width, 4] flattened. */
  data: Uint8Array;
  width: number;
  height: number;
  /** The composed mouth opening (MNS/1024) of the rendered frame these pixels show. */
  mouthOpening: number;
}

export interface MouthWatch {
  /** Watch at least this long, ms of page time (default 0: one frame). */
  durationMs?: number;
  /** Keep watching while the demo's source is this one (e.g. until a sample has played to its end). */
  whileSource?: DemoSource;
  /** Keep the frame whose mouth opening was the widest (default: the first frame). */
  widest?: boolean;
}

/**
 * Watches the rendered face and returns the pixels of the mouth box (the test hook's `mouthBox`, fixed at the start)
 * in the frame whose mouth opening was the widest, or the first frame if `widest` is false.
 * Runs in the page right after the demo's own render of each frame, so the pixels and the opening match.
 */
export async function mouthPixels(page: Page, watch: MouthWatch = {}): Promise<Pixels> {
  const pixels = await page.evaluate(
    async ({ durationMs, widest, whileSource }) => {
      const hook = window.__speechfaceDemo;
      const box = hook?.mouthBox;
      const canvas = document.querySelector<HTMLCanvasElement>('#face-canvas');
      if (!hook || !box || !canvas) throw new Error('no mouth box or face canvas');
      const scale = canvas.width / canvas.clientWidth;
      const copy = document.createElement('canvas');
      copy.width = Math.max(1, Math.round(box.width * scale));
      copy.height = Math.max(1, Math.round(box.height * scale));
      const context = copy.getContext('2d', { willReadFrequently: true });
      if (!context) throw new Error('no 2D context');
      let best = { opening: Number.NEGATIVE_INFINITY, data: [] as number[] };
      const end = performance.now() + durationMs;
      do {
        await new Promise((resolve) => requestAnimationFrame(resolve));
        const opening = hook.history.at(-1)?.main.mouthOpening ?? 0;
        if (best.data.length > 0 && !(widest && opening > best.opening)) continue;
        context.drawImage(canvas, box.x * scale, box.y * scale, copy.width, copy.height, 0, 0, copy.width, copy.height);
        best = { opening, data: Array.from(context.getImageData(0, 0, copy.width, copy.height).data) };
      } while (performance.now() < end || (whileSource !== null && hook.source === whileSource));
      return { data: best.data, width: copy.width, height: copy.height, mouthOpening: best.opening };
    },
    { durationMs: watch.durationMs ?? 0, widest: watch.widest ?? false, whileSource: watch.whileSource ?? null },
  );
  return { ...pixels, data: Uint8Array.from(pixels.data) };
}
