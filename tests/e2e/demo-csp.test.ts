// The built demo, served by a plain static server with a strict Content-Security-Policy (WebAssembly needs
// 'wasm-unsafe-eval', nothing else is relaxed): it starts, a sample sentence moves the face, nothing is blocked, and
// no request leaves the origin.
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext } from 'playwright-core';
import { STRICT_CSP, buildDemo, launchChromium, startStaticServer, watchPage, type StaticServer } from './browser.ts';
import { historySince, pageSeconds, waitForDemoReady, waitForMouthOpening } from './demoPage.ts';

describe('the built demo under a strict Content-Security-Policy', () => {
  let server: StaticServer;
  let browser: BrowserContext;
  let close: () => Promise<void>;

  beforeAll(async () => {
    const outDir = mkdtempSync(join(tmpdir(), 'speechface-demo-build-'));
    await buildDemo(outDir);
    server = await startStaticServer(outDir, { 'content-security-policy': STRICT_CSP });
    ({ browser, close } = await launchChromium());
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  it('starts, speaks a sample with a moving face, and breaks no rule of the policy', async () => {
    const page = await browser.newPage();
    const problems = watchPage(page, server.url);
    const violations: string[] = [];
    await page.exposeFunction('__reportViolation', (text: string) => violations.push(text));
    await page.addInitScript(() => {
      document.addEventListener('securitypolicyviolation', (event) =>
        (window as unknown as { __reportViolation(text: string): void }).__reportViolation(
          `${event.violatedDirective} ${event.blockedURI}`,
        ),
      );
    });
    await page.goto(server.url);
    await waitForDemoReady(page);
    const started = await pageSeconds(page);
    await page.click('#samples button[data-sample="grid-bbaf3s"]');
    await waitForMouthOpening(page, 40);
    expect((await historySince(page, started)).length).toBeGreaterThan(0);
    expect(violations).toEqual([]);
    expect(problems.errors).toEqual([]);
    expect(problems.foreignRequests).toEqual([]);
    expect(
      server.requests.some((path) => path.endsWith('.wasm')),
      'onnxruntime-web wasm from the origin',
    ).toBe(true);
    expect(
      server.requests.some((path) => path.endsWith('.onnx')),
      'the model from the origin',
    ).toBe(true);
    await page.close();
  });
});
