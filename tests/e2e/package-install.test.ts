// The newcomer's experience of the npm package: `npm pack`, install the tarball into a fresh Vite + three.js app
// (its vite, three and onnxruntime-web at the lockfile's versions), build it with the README's own example as its
// main.js, serve the build from a plain static server with a strict CSP, and check in Chromium that the face moves.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext } from 'playwright-core';
import {
  REPOSITORY_ROOT,
  STRICT_CSP,
  launchChromium,
  startStaticServer,
  watchPage,
  type StaticServer,
} from './browser.ts';
import { SPEECH_SAMPLE } from './demoFixtures.ts';
import { DEFAULT_MODEL_NAMES } from '../../src/inference/modelChoice.ts';
import {
  ELEMENT_APP_FILES,
  drawsOnAndOffScreen,
  listenAndStop,
  plainElementSite,
  removeElement,
  runSpeakingElement,
  showAvatar,
  type ElementRun,
} from './elementPages.ts';
import { createPackageApp, listFiles, readmeCodeBlock, type PackageApp } from './packageApp.ts';

const README_MARKER = "<!-- package-install.test.ts uses the next code block as its app's main.js -->";

/** The README's example app: the first ```js block after the marker. */
export function readmeExample(): string {
  return readmeCodeBlock(README_MARKER, 'js');
}

// The test's only addition to the README's code: a handle on its face, read by the test.
const TEST_HANDLE = '\nwindow.__app = { face, speech };\n';

describe('the packed package in a fresh Vite + three.js app', () => {
  let app: PackageApp;
  let server: StaticServer;
  let plainServer: StaticServer;
  let browser: BrowserContext;
  let close: () => Promise<void>;

  beforeAll(async () => {
    app = createPackageApp({
      'index.html':
        '<!doctype html>\n<html><head><meta charset="utf-8"><title>app</title><link rel="icon" href="data:,"></head>' +
        '<body><button id="speak">Speak</button><script type="module" src="./main.js"></script></body></html>\n',
      'main.js': readmeExample() + TEST_HANDLE,
      'public/hello.wav': readFileSync(SPEECH_SAMPLE),
      ...ELEMENT_APP_FILES,
      'public/arkit-face.glb': readFileSync(join(REPOSITORY_ROOT, 'public/avatars/arkit-face.glb')),
      'public/vrm1-face.vrm': readFileSync(join(REPOSITORY_ROOT, 'tests/fixtures/avatars/vrm1-face.vrm')),
    });
    server = await startStaticServer(join(app.dir, 'dist'), { 'content-security-policy': STRICT_CSP });
    const plain = plainElementSite(join(app.dir, 'node_modules'), readFileSync(SPEECH_SAMPLE));
    plainServer = await startStaticServer(plain.root, { 'content-security-policy': plain.csp });
    ({ browser, close } = await launchChromium({ fakeMicrophoneWav: SPEECH_SAMPLE })); // for el.listen()
  }, 400_000);

  afterAll(async () => {
    await close?.();
    await server?.close();
    await plainServer?.close();
  });

  it('ships ESM, type declarations, the worklet and the default models', () => {
    const models = [...new Set(['default', ...Object.values(DEFAULT_MODEL_NAMES)])].flatMap((name) => [
      `dist/models/${name}.json`,
      `dist/models/${name}.onnx`,
    ]);
    for (const file of ['dist/index.js', 'dist/index.d.ts', ...models]) expect(app.packedFiles).toContain(file);
    expect(app.packedFiles.some((file) => /^dist\/[^/]*[Ww]orklet[^/]*\.js$/.test(file))).toBe(true);
    expect(app.packedFiles.some((file) => file.startsWith('src/') || file.startsWith('tests/'))).toBe(false);
  });

  it("copies the worklet, the model and onnxruntime-web's wasm into the app's build", () => {
    const built = listFiles(join(app.dir, 'dist'));
    expect(built.some((file) => file.endsWith('.wasm'))).toBe(true);
    expect(built.some((file) => file.endsWith('.onnx'))).toBe(true);
    expect(built.some((file) => /[Ww]orklet.*\.js$/.test(file))).toBe(true);
  });

  it('moves the face with speech, from its own origin only', async () => {
    const page = await browser.newPage();
    const problems = watchPage(page, server.url);
    await page.goto(server.url);
    await page.waitForFunction(() => 'face' in ((window as { __app?: object }).__app ?? {}), undefined, {
      timeout: 90_000,
    });
    const restingJaw = await page.evaluate(() => (window as unknown as AppWindow).__app.face.faps[3] ?? 0);
    await page.click('#speak');
    // FAP 3 (open_jaw, MNS/1024) of the face's composed frame, polled every render.
    const widest = await page.evaluate(async () => {
      const face = (window as unknown as AppWindow).__app.face;
      // Until it opens (a condition; the 60 s guard only ends a face that never moves, for the assertion to say so).
      let widest = 0;
      const end = performance.now() + 60_000;
      while (widest <= 40 && performance.now() < end) {
        widest = Math.max(widest, (face.faps[3] ?? 0) - (face.faps[4] ?? 0) - (face.faps[5] ?? 0));
        await new Promise((resolve) => requestAnimationFrame(resolve));
      }
      return widest;
    });
    expect(Math.abs(restingJaw)).toBeLessThan(5);
    expect(widest, 'widest mouth opening while speaking, MNS/1024').toBeGreaterThan(40);
    expect(problems.errors, `not found: ${server.notFound.join(', ')}`).toEqual([]);
    expect(problems.foreignRequests).toEqual([]);
    await page.close();
  });

  it("speaks and listens through README's one-tag page: an import map over node_modules, no bundler, a strict CSP", async () => {
    const page = await browser.newPage();
    const problems = watchPage(page, plainServer.url);
    const libraryWarnings: string[] = [];
    page.on('console', (message) => {
      if (message.type() === 'warning' && message.text().startsWith('speechface:'))
        libraryWarnings.push(message.text());
    });
    const workers: string[] = [];
    page.on('worker', (worker) => workers.push(worker.url()));
    await page.goto(plainServer.url);
    await page.evaluate(COUNT_MAIN_THREAD_INFERENCE);
    const run = await runSpeakingElement(page, { clickSelector: '#speak' });
    expectSpeakingElement(run, 'A talking face');
    expect(run.restingHeadMotion, 'idle head motion at rest, 1e-5 rad').toBeGreaterThan(0);
    const listened = await listenAndStop(page); // the capture worklet, found next to dist/ without a bundler
    expect(listened).toMatchObject({ stateListening: 'listening', stateAfter: 'ready', errors: [] });
    expect(listened.widestMouth, 'widest mouth opening from the microphone, MNS/1024').toBeGreaterThan(40);
    // Every source's frames, el.tts (a push source) too, came from the analysis Worker, which imported
    // onnxruntime-web from the import map's URL that the page resolved for it: the page's own session ran no
    // inference.
    expectSpeakingElement(await runSpeakingElement(page, { ttsUrl: './hello.wav' }), 'A talking face');
    expect(workers.some((url) => url.endsWith('/speechface/dist/analysisWorker.js'))).toBe(true);
    const mainThreadRuns = (): Promise<number | undefined> =>
      page.evaluate(() => (window as { __mainThreadRuns?: number }).__mainThreadRuns);
    expect(await mainThreadRuns()).toBe(0);
    expect(await removeElement(page)).toEqual(RELEASED);
    expect(problems.errors, `not found: ${plainServer.notFound.join(', ')}`).toEqual([]);
    expect(libraryWarnings).toEqual([]);
    expect(problems.foreignRequests).toEqual([]);
    await page.close();
  });

  it('speaks as <speech-face> in the Vite app: speak() resolving once played, idle still under reduced motion, an ARKit avatar through el.tts, no drawing off-screen', async () => {
    const page = await browser.newPage();
    await page.emulateMedia({ reducedMotion: 'reduce' });
    const problems = watchPage(page, server.url);
    await page.goto(`${server.url}element.html`);
    const run = await runSpeakingElement(page, { url: '/hello.wav' });
    expectSpeakingElement(run, 'The test face');
    expect(run.played).toBe(true);
    expect(run.events.indexOf('played')).toBeGreaterThan(run.events.lastIndexOf('speechend'));
    expect(run.restingHeadMotion, 'idle head motion at rest, 1e-5 rad').toBe(0);
    expect(await showAvatar(page, '/arkit-face.glb')).toEqual({ shown: true });
    const tts = await runSpeakingElement(page, { ttsUrl: '/hello.wav' });
    expectSpeakingElement(tts, 'The test face');
    const draws = await drawsOnAndOffScreen(page); // WebGL draw calls over 10 frames
    expect(draws.onScreen).toBeGreaterThan(0);
    expect(draws.offScreen, 'draws while out of the viewport').toBe(0);
    expect(draws.back).toBeGreaterThan(0);
    expect(await removeElement(page)).toEqual(RELEASED);
    expect(problems.errors, `not found: ${server.notFound.join(', ')}`).toEqual([]);
    expect(problems.foreignRequests).toEqual([]);
    await page.close();
  });

  it("speaks through a real VRM 1.0 given three-vrm's VRMLoaderPlugin in the Vite app: the VRM's own aa morph opens", async () => {
    const page = await browser.newPage();
    const problems = watchPage(page, server.url);
    await page.goto(`${server.url}vrm.html`);
    await page.waitForFunction(() => (window as unknown as { __vrm?: unknown }).__vrm !== undefined, undefined, {
      timeout: 60_000,
    });
    const run = await runSpeakingElement(page, { url: '/hello.wav' });
    expectSpeakingElement(run, 'The VRM face');
    const widestAa = await page.evaluate(() => (window as unknown as { __widestAa: number }).__widestAa);
    expect(widestAa, "widest influence of the VRM's MTH_A morph (its aa expression), 0..1").toBeGreaterThan(0.3);
    expect(problems.errors, `not found: ${server.notFound.join(', ')}`).toEqual([]);
    await page.close();
  });
});

/** What every `<speech-face>` run must show: a labelled, unfocusable image that speaks, with its events in order. */
function expectSpeakingElement(run: ElementRun, label: string): void {
  expect([run.role, run.label, run.canvasFocusable, run.stateBefore]).toEqual(['img', label, false, 'ready']);
  const at = (event: string): number => run.events.indexOf(event);
  expect(at('state:speaking'), run.events.join(' ')).toBeGreaterThanOrEqual(0);
  expect(at('speechstart')).toBeGreaterThan(at('state:speaking'));
  expect(at('speechend')).toBeGreaterThan(at('speechstart'));
  expect(run.events.lastIndexOf('speechend')).toBeLessThan(run.events.lastIndexOf('state:ready'));
  expect(run.events.filter((event) => event.startsWith('error:'))).toEqual([]);
  expect(run.widestMouth, 'widest mouth opening while speaking, MNS/1024').toBeGreaterThan(40);
}

/**
 * Counts the page's own onnxruntime-web inference calls in `window.__mainThreadRuns` (the module of its import map,
 * the one the library's main thread uses). A string: the test runner would rewrite an `import()` in a function.
 */
const COUNT_MAIN_THREAD_INFERENCE = `import('onnxruntime-web/wasm').then(({ InferenceSession }) => {
  window.__mainThreadRuns = 0;
  const run = InferenceSession.prototype.run;
  InferenceSession.prototype.run = function (...args) {
    window.__mainThreadRuns += 1;
    return run.apply(this, args);
  };
})`;

const RELEASED = { state: 'detached', runtime: 'disposed', audio: 'closed', glLost: true, children: 0 };

interface AppWindow {
  __app: { face: { faps: Float32Array } };
}
