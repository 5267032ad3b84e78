// The demo as a static site: `npm run build:demo`'s output (scripts/build-demo.mjs), served from a sub-path by a plain
// node:http file server (no Vite), loads in Chromium, speaks a sample and listens to the (fake) microphone through
// its worklet: every file it asks for is in the build (no 404), under the sub-path, and on 127.0.0.1. With the
// COOP/COEP headers the README gives, the page is cross-origin isolated and still speaks. The models run in the
// analysis Worker (onnxruntime-web bundled into its script, one thread): the page itself never loads onnxruntime-web.
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext } from 'playwright-core';
import { buildDemo, launchChromium, startStaticServer, watchPage, type StaticServer } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { DEFAULT_MODEL_NAMES } from '../../src/inference/modelChoice.ts';
import { historySince, pageSeconds, readHook, waitForDemoReady, waitForMouthOpening } from './demoPage.ts';

/** Where the site is mounted, as a static host serves a project's pages. */
const SUB_PATH = '/speechface/demo/';

describe('the built demo on a plain static file server', () => {
  let outDir: string;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  const servers: StaticServer[] = [];

  beforeAll(async () => {
    outDir = mkdtempSync(join(tmpdir(), 'speechface-demo-site-'));
    await buildDemo(outDir);
    ({ browser, close } = await launchChromium({ fakeMicrophoneWav: speechBetweenSilences(1).path }));
  });

  afterAll(async () => {
    await close?.();
    await Promise.all(servers.map((server) => server.close()));
    if (outDir) rmSync(outDir, { recursive: true, force: true }); // 19 MB of build
  });

  /**
   * Serves the build under SUB_PATH with `headers`, opens it, plays a sample, then (if `listen`) listens to the
   * microphone for 25 model frames (1 s of its clock); what the page and the server saw.
   */
  async function speakOnce(headers: Record<string, string>, listen: boolean) {
    const server = await startStaticServer(outDir, headers, SUB_PATH);
    servers.push(server);
    const page = await browser.newPage();
    const problems = watchPage(page, server.url);
    await page.goto(server.url);
    await waitForDemoReady(page);
    const started = await pageSeconds(page);
    await page.click('#samples button[data-sample="grid-bbaf3s"]');
    await waitForMouthOpening(page, 40);
    const frames = (await historySince(page, started)).length;
    if (listen) {
      await page.click('#mic-button');
      await page.waitForFunction(() => window.__speechfaceDemo?.source === 'microphone', undefined, {
        timeout: 30_000,
      });
      const before = (await readHook(page)).modelFrames;
      await page.waitForFunction((count) => (window.__speechfaceDemo?.modelFrames ?? 0) >= count, before + 25, {
        timeout: 30_000,
      });
    }
    const isolated = await page.evaluate(() => globalThis.crossOriginIsolated);
    await page.close();
    return { server, problems, frames, isolated };
  }

  it('loads from a sub-path, speaks a sample and hears the microphone, with no 404 and no request off 127.0.0.1', async () => {
    const { server, problems, frames } = await speakOnce({}, true);
    expect(frames, 'render frames since the click').toBeGreaterThan(0);
    expect(server.notFound).toEqual([]);
    expect(problems.foreignRequests).toEqual([]);
    expect(problems.errors).toEqual([]);
    expect(server.requests.filter((path) => !path.startsWith(SUB_PATH))).toEqual([]);
    // The runtime's own choice (the demo's "Default"): each kind's shipped model.
    const shipped = [...new Set(Object.values(DEFAULT_MODEL_NAMES))].join('|');
    for (const file of [
      new RegExp(`/models/(${shipped})[.\\w]*\\.onnx$`),
      /\/assets\/ort-wasm-simd-threaded-[\w-]+\.wasm$/,
      // The microphone is read in the analysis Worker in Chromium, without the capture worklet (docs/api-runtime.md
      // "Which capture runs where").
      /analysisWorker/,
    ])
      expect(
        server.requests.some((path) => file.test(path)),
        `${file} fetched from the build`,
      ).toBe(true);
    expect(
      runtimeChunkLoads(server),
      'loads of the main-thread onnxruntime-web chunk (the Worker runs the models)',
    ).toBe(0);
  });

  it('is cross-origin isolated with the COOP and COEP headers and still speaks, the models in the analysis Worker', async () => {
    const { server, problems, frames, isolated } = await speakOnce(
      {
        'cross-origin-opener-policy': 'same-origin',
        'cross-origin-embedder-policy': 'require-corp',
      },
      false,
    );
    expect(isolated, 'crossOriginIsolated').toBe(true);
    // The Worker's session runs one thread even here (analysisWorker.ts), so no onnxruntime-web thread starts and the
    // page's own chunk of it is never loaded.
    expect(runtimeChunkLoads(server), 'loads of the main-thread onnxruntime-web chunk').toBe(0);
    expect(server.requests.some((path) => /analysisWorker/.test(path))).toBe(true);
    expect(frames, 'render frames since the click').toBeGreaterThan(0);
    expect(server.notFound).toEqual([]);
    expect(problems.errors).toEqual([]);
  });
});

/** How many times the build's onnxruntime-web chunk (vite.config.ts; the main-thread fallback's) was fetched. */
function runtimeChunkLoads(server: StaticServer): number {
  return server.requests.filter((path) => /\/assets\/onnxruntime-web-[\w-]+\.js$/.test(path)).length;
}
