// Renders the README images of the default face (neutral, visemes, expressions) into docs/images/ through
// headless Chromium (Debian's, via playwright-core; WebGL through SwiftShader).
// Run: node scripts/face/render-images.mjs [--only NAME]

import { mkdirSync } from 'node:fs';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { createServer } from 'vite';

const root = new URL('../..', import.meta.url).pathname;
const outDir = join(root, 'docs/images');
const SHOTS = [
  { name: 'face-neutral', state: {} },
  { name: 'face-three-quarter', state: { yaw: 0.6 } },
  { name: 'face-viseme-aa', state: { viseme: 10 } },
  { name: 'face-viseme-ou', state: { viseme: 14 } },
  { name: 'face-viseme-ih', state: { viseme: 12 } },
  { name: 'face-viseme-PP', state: { viseme: 1 } },
  { name: 'face-viseme-FF', state: { viseme: 2 } },
  { name: 'face-viseme-TH', state: { viseme: 3 } },
  { name: 'face-joy', state: { expression: 'joy' } },
  { name: 'face-sadness', state: { expression: 'sadness' } },
  { name: 'face-anger', state: { expression: 'anger' } },
  { name: 'face-fear', state: { expression: 'fear' } },
  { name: 'face-disgust', state: { expression: 'disgust' } },
  { name: 'face-surprise', state: { expression: 'surprise' } },
  { name: 'face-joy-speaking-aa', state: { expression: 'joy', viseme: 10 } },
  { name: 'face-blink', state: { faps: { 19: 1024, 20: 1024 } } },
];

const only = process.argv.includes('--only') ? process.argv[process.argv.indexOf('--only') + 1].split(',') : null;
mkdirSync(outDir, { recursive: true });
// No dependency pre-bundling: three.js is plain ES modules, and scanning the whole repository takes minutes.
const server = await createServer({
  configFile: false,
  root,
  server: { port: 0, host: '127.0.0.1' },
  optimizeDeps: { noDiscovery: true, include: [] },
  logLevel: 'error',
});
await server.listen();
const url = server.resolvedUrls.local[0];
const browser = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), 'speechface-render-')), {
  executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader'],
  viewport: { width: 640, height: 720 },
});
try {
  const page = await browser.newPage();
  let pageError = null;
  page.on('pageerror', (error) => (pageError = error));
  const fields = process.argv.includes('--data') ? 'data' : 'hand';
  await page.goto(`${url}scripts/face/face-page.html?fields=${fields}`, { waitUntil: 'commit' });
  for (let waited = 0; !(await page.evaluate(() => Boolean(window.facePage || window.facePageError))); waited++) {
    if (pageError) throw pageError;
    if (waited > 240) throw new Error('the face page did not start within 120 s');
    await page.waitForTimeout(500);
  }
  const error = await page.evaluate(() => window.facePageError);
  if (error) throw new Error(error);
  console.log('face built in', await page.evaluate(() => Math.round(window.facePage.buildMilliseconds)), 'ms');
  for (const shot of SHOTS) {
    if (only && !only.includes(shot.name)) continue;
    await page.evaluate((state) => window.facePage.show(state), shot.state);
    const file = process.argv.includes('--data') ? `${shot.name}-data.png` : `${shot.name}.png`;
    await page.locator('#view').screenshot({ path: join(outDir, file) });
    console.log('wrote', `docs/images/${file}`);
  }
} finally {
  await browser.close();
  await server.close();
}
