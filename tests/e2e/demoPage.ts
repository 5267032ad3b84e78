// Driving the demo page in the browser tests: wait until it is ready, read its test hook (demo/testHook.ts).
import { afterAll, beforeAll } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import type { DemoHistorySample, SpeechfaceDemoHook } from '../../demo/testHook.ts';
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

/** The RGBA pixels of the face canvas inside `box` (CSS pixels of the canvas), read back from WebGL. */
export async function mouthPixels(page: Page): Promise<{ data: Uint8Array; width: number; height: number }> {
  const pixels = await page.evaluate(() => {
    const box = window.__speechfaceDemo?.mouthBox;
    const canvas = document.querySelector<HTMLCanvasElement>('#face-canvas');
    if (!box || !canvas) throw new Error('no mouth box or face canvas');
    const scale = canvas.width / canvas.clientWidth;
    const copy = document.createElement('canvas');
    copy.width = Math.max(1, Math.round(box.width * scale));
    copy.height = Math.max(1, Math.round(box.height * scale));
    const context = copy.getContext('2d');
    if (!context) throw new Error('no 2D context');
    context.drawImage(canvas, box.x * scale, box.y * scale, copy.width, copy.height, 0, 0, copy.width, copy.height);
    const image = context.getImageData(0, 0, copy.width, copy.height);
    return { data: Array.from(image.data), width: image.width, height: image.height };
  });
  return { data: Uint8Array.from(pixels.data), width: pixels.width, height: pixels.height };
}
