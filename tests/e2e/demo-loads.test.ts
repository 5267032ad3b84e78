import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { launchChromium, startDemoServer } from './browser.ts';

describe('the demo site', () => {
  let server: ViteDevServer;
  let url: string;
  let browser: BrowserContext;
  let close: () => Promise<void>;

  beforeAll(async () => {
    ({ server, url } = await startDemoServer());
    ({ browser, close } = await launchChromium());
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  it('loads with no console errors and no request leaving the origin', async () => {
    const page = await browser.newPage();
    const errors: string[] = [];
    const foreignRequests: string[] = [];
    page.on('console', (message) => {
      if (message.type() === 'error') errors.push(message.text());
    });
    page.on('pageerror', (error) => errors.push(String(error)));
    page.on('request', (request) => {
      if (!request.url().startsWith(url) && !request.url().startsWith('data:') && !request.url().startsWith('blob:'))
        foreignRequests.push(request.url());
    });
    await page.goto(url);
    expect(await page.locator('h1').textContent()).toContain('speechface');
    expect(await page.title()).toContain('speechface');
    expect(errors).toEqual([]);
    expect(foreignRequests).toEqual([]);
    await page.close();
  });
});
