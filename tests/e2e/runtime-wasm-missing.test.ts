// onnxruntime-web's runtime files missing or stalled, in real Chromium: SpeechFace.create() rejects with
// MODEL_LOAD_FAILED naming the URL and the fix (serve the .wasm, or set wasmPaths) within a bounded time, never a
// page stuck on "loading". The runtime files come from a stub server on 127.0.0.1 (another origin, CORS allowed).
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { launchChromium } from './browser.ts';
import { startRuntimeServer } from './runtime-server.ts';

describe('SpeechFace.create when onnxruntime-web cannot load its wasm, in Chromium', () => {
  let server: ViteDevServer;
  let url: string;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  let stub: Server;
  let stubUrl: string;

  beforeAll(async () => {
    // /403/... answers 403, /stall/... answers HEAD and sends a GET's headers then nothing, anything else 404.
    stub = createServer((request, response) => {
      const headers = { 'access-control-allow-origin': '*', 'cross-origin-resource-policy': 'cross-origin' };
      if (request.url?.startsWith('/stall/')) {
        const wasm = { ...headers, 'content-type': 'application/wasm' };
        if (request.method === 'HEAD') response.writeHead(200, wasm).end();
        else response.writeHead(200, { ...wasm, 'content-length': '1000000' }).write('\0asm');
      } else response.writeHead(request.url?.startsWith('/403/') ? 403 : 404, headers).end();
    });
    await new Promise<void>((resolve) => stub.listen(0, '127.0.0.1', resolve));
    stubUrl = `http://127.0.0.1:${(stub.address() as AddressInfo).port}/`;
    ({ server, url } = await startRuntimeServer());
    ({ browser, close } = await launchChromium());
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
    stub?.closeAllConnections();
    await new Promise((resolve) => stub?.close(resolve));
  });

  async function createWith(wasmPaths: string | { wasm: string }, loadTimeoutSeconds: number) {
    const page: Page = await browser.newPage(); // a fresh page: onnxruntime-web initialises once per page
    try {
      await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 120_000 });
      await page.waitForFunction(() => window.pageReady === true, undefined, { timeout: 120_000 });
      return await page.evaluate(
        async ({ model, wasmPaths, loadTimeoutSeconds }) => {
          const { SpeechFace, isSpeechFaceError } = window.speechface;
          const outcome = await Promise.race([
            SpeechFace.create({ model, wasmPaths, loadTimeoutSeconds }).then(
              () => 'resolved',
              (error: unknown) => (isSpeechFaceError(error) ? error.message : `untyped: ${String(error)}`),
            ),
            // Only a guard against a hang (the test's own timeout is 120 s), not a bound on how long it may take.
            new Promise<string>((resolve) => setTimeout(() => resolve('pending'), 90_000)),
          ]);
          return { outcome };
        },
        { model: `${url}public/models/default.json`, wasmPaths, loadTimeoutSeconds },
      );
    } finally {
      await page.close();
    }
  }

  // No load timeout for a refused file: only the refusal itself can end it.
  it('rejects at once, naming the .mjs URL and the fix, when the wasmPaths folder answers 404', async () => {
    const { outcome } = await createWith(`${stubUrl}ort/`, Infinity);
    expect(outcome).toContain(`MODEL_LOAD_FAILED: fetching onnxruntime-web's runtime file ${stubUrl}ort/`);
    expect(outcome).toContain('ort-wasm-simd-threaded.mjs gave HTTP 404');
    expect(outcome).toContain('`wasmPaths` option');
  });

  it('rejects at once, naming the .wasm URL, when it answers 403', async () => {
    const wasm = `${stubUrl}403/ort-wasm-simd-threaded.wasm`;
    const { outcome } = await createWith({ wasm }, Infinity);
    expect(outcome).toContain(`${wasm} gave HTTP 403`);
  });

  it('rejects after loadTimeoutSeconds, naming the .wasm URL, when the .wasm download never completes', async () => {
    const wasm = `${stubUrl}stall/ort-wasm-simd-threaded.wasm`;
    const { outcome } = await createWith({ wasm }, 2);
    // The message names the configured 2 s: that timeout, and nothing else, ended it.
    expect(outcome).toContain(
      `MODEL_LOAD_FAILED: onnxruntime-web did not initialise within 2 s (its runtime from ${wasm}`,
    );
  });
});
