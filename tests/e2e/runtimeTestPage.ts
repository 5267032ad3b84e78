// Opens the runtime's browser-test page (tests/e2e/runtime-page.html) for the fault and soak tests, with the
// page-side helpers loaded as modules the dev server serves like the library's own sources: renderLoop.ts as
// `window.renderLoop`, streamingSoak.ts as `window.streamingSoak`. And the page's JavaScript heap, read through the
// DevTools protocol after a full garbage collection.
import type { BrowserContext, CDPSession, Page } from 'playwright-core';

declare global {
  interface Window {
    renderLoop: typeof import('./renderLoop.ts');
    streamingSoak: typeof import('./streamingSoak.ts');
  }
}

/** A new page on `serverUrl`'s test page, ready: `window.speechface` and `window.renderLoop` are there. */
export async function openRuntimePage(browser: BrowserContext, serverUrl: string): Promise<Page> {
  const page = await browser.newPage();
  await page.goto(`${serverUrl}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 120_000 });
  await page.waitForFunction(() => window.pageReady === true, undefined, { timeout: 120_000 });
  await page.addScriptTag({
    type: 'module',
    content:
      "import * as renderLoop from '/tests/e2e/renderLoop.ts'; window.renderLoop = renderLoop;\n" +
      "import * as streamingSoak from '/tests/e2e/streamingSoak.ts'; window.streamingSoak = streamingSoak;",
  });
  await page.waitForFunction(() => window.renderLoop && window.streamingSoak, undefined, { timeout: 60_000 });
  return page;
}

/** The page's heap after a full garbage collection, bytes: V8's (JavaScript) and Blink's (DOM and audio objects). */
export interface HeapUsage {
  javaScriptBytes: number;
  embedderBytes: number;
}

export async function measureHeap(cdp: CDPSession): Promise<HeapUsage> {
  await cdp.send('HeapProfiler.collectGarbage');
  const usage = await cdp.send('Runtime.getHeapUsage');
  return { javaScriptBytes: usage.usedSize, embedderBytes: usage.embedderHeapUsedSize };
}
