// The default face in headless Chromium (WebGL through SwiftShader): it renders, and FAPs change the picture
// where they should: the mouth for the jaw, the eyes for a blink, and not the other way round.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import { createServer, type ViteDevServer } from 'vite';
import { REPOSITORY_ROOT, launchChromium, watchPage } from './browser.ts';
import type { FaceState } from '../../scripts/face/facePage.ts';

/** Mean absolute RGB difference (0-255) below which a region counts as unchanged. */
const UNCHANGED = 1.5;
/** ... and above which it counts as visibly changed. */
const CHANGED = 6;

describe('the default face in a browser', () => {
  let server: ViteDevServer;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  let page: Page;
  let problems: ReturnType<typeof watchPage>;

  beforeAll(async () => {
    server = await createServer({
      configFile: false,
      root: REPOSITORY_ROOT,
      logLevel: 'error',
      server: { port: 0, host: '127.0.0.1' },
      // three.js is plain ES modules: no pre-bundling, so no reload after the first request.
      optimizeDeps: { noDiscovery: true, include: [] },
    });
    await server.listen();
    const url = server.resolvedUrls!.local[0]!;
    ({ browser, close } = await launchChromium());
    page = await browser.newPage();
    await page.setViewportSize({ width: 640, height: 720 });
    problems = watchPage(page, url);
    await page.goto(`${url}scripts/face/face-page.html`, { waitUntil: 'commit' });
    await page.waitForFunction(() => window.facePage !== undefined || window.facePageError !== undefined, null, {
      timeout: 150_000,
    });
    const error = await page.evaluate(() => window.facePageError);
    if (error) throw new Error(error);
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  const snapshot = (name: string, state: FaceState): Promise<void> =>
    page.evaluate(([n, s]) => window.facePage!.snapshot(n, s), [name, state] as const);
  const difference = (a: string, b: string, landmark: number, radius: number): Promise<number> =>
    page.evaluate(
      ([first, second, point, r]) => {
        const centre = window.facePage!.screenPoint(point);
        return window.facePage!.difference(first, second, centre, r);
      },
      [a, b, landmark, radius] as const,
    );

  it('renders a head that fills the frame, with no page errors', async () => {
    await snapshot('neutral', {});
    await snapshot('neutral-again', {});
    const coverage = await page.evaluate(() => window.facePage!.coverage('neutral'));
    expect(coverage).toBeGreaterThan(0.25);
    expect(await difference('neutral', 'neutral-again', 13, 60)).toBe(0); // deterministic
    expect(problems.errors, problems.errors.join('\n')).toEqual([]);
  });

  it('changes the mouth and not the eyes when the jaw opens', async () => {
    await snapshot('jaw', { faps: { 3: 700, 5: -700, 4: -150 } });
    const mouth = await difference('neutral', 'jaw', 14, 45);
    const leftEye = await difference('neutral', 'jaw', 473, 25);
    const rightEye = await difference('neutral', 'jaw', 468, 25);
    expect(mouth).toBeGreaterThan(CHANGED);
    expect(leftEye).toBeLessThan(UNCHANGED);
    expect(rightEye).toBeLessThan(UNCHANGED);
  });

  it('changes both eyes and not the mouth for a blink', async () => {
    await snapshot('blink', { faps: { 19: 1024, 20: 1024 } });
    expect(await difference('neutral', 'blink', 473, 25)).toBeGreaterThan(CHANGED);
    expect(await difference('neutral', 'blink', 468, 25)).toBeGreaterThan(CHANGED);
    expect(await difference('neutral', 'blink', 14, 45)).toBeLessThan(UNCHANGED);
  });

  it("closes only the left eye (the face's own left, screen right) for FAP 19 alone", async () => {
    await snapshot('wink', { faps: { 19: 1024 } });
    const left = await page.evaluate(() => window.facePage!.screenPoint(473));
    const right = await page.evaluate(() => window.facePage!.screenPoint(468));
    expect(left[0]).toBeGreaterThan(right[0]); // seen from the front, the face's left is on the screen's right
    expect(await difference('neutral', 'wink', 473, 25)).toBeGreaterThan(CHANGED);
    expect(await difference('neutral', 'wink', 468, 25)).toBeLessThan(UNCHANGED);
  });

  it('moves the lip corners for a smile, and the viseme aa opens the mouth', async () => {
    await snapshot('joy', { expression: 'joy' });
    await snapshot('aa', { viseme: 10 });
    expect(await difference('neutral', 'joy', 291, 25)).toBeGreaterThan(CHANGED);
    expect(await difference('neutral', 'aa', 14, 45)).toBeGreaterThan(CHANGED);
  });
});
