// The packed package in a fresh app bundled by webpack 5 instead of Vite: `npm pack`, install the tarball with three
// and onnxruntime-web (the lockfile's versions), build the README's lip-sync core (its example without the face)
// with webpack's Node API in production mode and the README's webpack.config.js, serve the output from a plain
// static server with a strict CSP, and check in Chromium that frames come out of the analysis Worker, with every
// file (the Worker, the capture worklet, the models, onnxruntime-web's wasm) from the page's own origin.
// The webpack is the repository's devDependency (the version a user's `npm install webpack` gets from the lockfile).
import { readFileSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import webpack, { type Configuration, type StatsAsset } from 'webpack';
import {
  STRICT_CSP,
  launchChromium,
  startStaticServer,
  watchPage,
  type PageProblems,
  type StaticServer,
} from './browser.ts';
import { SPEECH_SAMPLE } from './demoFixtures.ts';
import { installPackageApp, readmeCodeBlock, type PackageApp } from './packageApp.ts';

const README_MARKER =
  '<!-- package-webpack.test.ts builds its app with the next code block as its webpack.config.js -->';

/**
 * The app's entry: the README example's lip-sync lines (create, connect a bufferSource on a click, update per
 * animation frame), after the test's counter of onnxruntime sessions the main thread creates (onnxruntime-web's
 * module, which webpack shares with the library's main-thread chunk), and with a handle for the test.
 */
const MAIN_JS = `import { SpeechFace, bufferSource, microphoneSource } from 'speechface';

// The test's: count the main thread's onnxruntime sessions.
const { InferenceSession } = await import('onnxruntime-web/wasm');
window.__mainThreadSessions = 0;
const createSession = InferenceSession.create.bind(InferenceSession);
InferenceSession.create = (...args) => {
  window.__mainThreadSessions += 1;
  return createSession(...args);
};

const speech = await SpeechFace.create(); // the default model, served from your origin with the package's code

document.querySelector('#speak').onclick = async () => {
  await speech.resume(); // browsers start audio only from a user gesture
  await speech.connect(bufferSource('/hello.wav')); // analysed ahead, played in sync with the face
};

let last; // the previous animation frame's time, ms
const render = (now) => {
  speech.update(last === undefined ? 0 : (now - last) / 1000); // seconds
  last = now;
  requestAnimationFrame(render);
};
requestAnimationFrame(render);

// The test's handle.
window.__app = { speech, SpeechFace, microphoneSource };
`;

const INDEX_HTML =
  '<!doctype html>\n<html><head><meta charset="utf-8"><title>app</title><link rel="icon" href="data:,"></head>' +
  '<body><button id="speak">Speak</button><script src="./main.js"></script></body></html>\n';

/** What a page run reports: FAP 3 (open_jaw, MNS/1024) of every model frame, and the mouth's widest opening. */
interface Run {
  jaw: number[];
  finite: boolean;
  widestMouth: number;
  mainThreadSessions: number;
  mainThreadModel: boolean;
}

describe('the packed package in a fresh webpack 5 app', () => {
  let app: PackageApp;
  let assets: StatsAsset[];
  let errors: string[];
  let warnings: string[];
  let server: StaticServer;
  let browser: BrowserContext;
  let close: () => Promise<void>;

  beforeAll(async () => {
    const packing = performance.now();
    app = installPackageApp(
      {
        'main.js': MAIN_JS,
        'webpack.config.js': readmeCodeBlock(README_MARKER, 'js'),
      },
      ['three', 'onnxruntime-web'],
    );
    const config = (
      (await import(pathToFileURL(join(app.dir, 'webpack.config.js')).href)) as { default: Configuration }
    ).default;
    console.log(`npm run build, npm pack, npm install: ${((performance.now() - packing) / 1000).toFixed(1)} s`);
    const started = performance.now();
    // `npx webpack` in the app's folder: its context is the app.
    const stats = await new Promise<webpack.Stats>((resolve, reject) => {
      const compiler = webpack({ context: app.dir, ...config });
      compiler.run((error, result) => {
        compiler.close(() =>
          error || !result ? reject(error ?? new Error('webpack gave no stats')) : resolve(result),
        );
      });
    });
    const json = stats.toJson({ all: false, assets: true, errors: true, warnings: true, cachedAssets: true });
    console.log(`webpack production build: ${((performance.now() - started) / 1000).toFixed(1)} s`);
    for (const asset of json.assets ?? []) console.log(`  ${asset.name} ${(asset.size / 1024).toFixed(1)} KiB`);
    assets = json.assets ?? [];
    errors = (json.errors ?? []).map((error) => error.message);
    // The size hints (onnxruntime-web's 14 MB wasm is over webpack's 244 KiB advice) are advice, not problems.
    warnings = (json.warnings ?? [])
      .map((warning) => warning.message)
      .filter((message) => !/size limit|performance recommendations/.test(message));
    const dist = join(app.dir, 'dist');
    writeFileSync(join(dist, 'index.html'), INDEX_HTML);
    writeFileSync(join(dist, 'hello.wav'), readFileSync(SPEECH_SAMPLE));
    server = await startStaticServer(dist, { 'content-security-policy': STRICT_CSP });
    ({ browser, close } = await launchChromium({ fakeMicrophoneWav: SPEECH_SAMPLE }));
  }, 400_000);

  afterAll(async () => {
    await close?.();
    await server?.close();
    // The app (its node_modules: 195 MB) and the tarball's folder.
    if (app) for (const dir of [app.dir, dirname(app.tarball)]) rmSync(dir, { recursive: true, force: true });
  });

  it("emits the analysis Worker, the capture worklet, the models and onnxruntime-web's wasm, without a warning", () => {
    expect(errors).toEqual([]);
    expect(warnings).toEqual([]);
    const sources = assets.map((asset) => String(asset.info.sourceFilename ?? '').split('?')[0]);
    // Every shipped model's files (what the package holds in dist/models/), the worklet and the wasm.
    const models = app.packedFiles.filter((file) => file.startsWith('dist/models/'));
    expect(models.length).toBeGreaterThan(0);
    for (const file of [
      ...models.map((model) => `node_modules/speechface/${model}`),
      'node_modules/speechface/dist/captureWorklet.js',
      'node_modules/onnxruntime-web/dist/ort-wasm-simd-threaded.wasm',
    ])
      expect(sources).toContain(file);
    // The Worker is a chunk of its own, named by the library's `new Worker(…, { name })`.
    expect(assets.map((asset) => asset.name)).toContain('speechface-analysis.js');
  });

  it('moves the mouth from a bufferSource, analysed in the Worker, every request to its own origin', async () => {
    const { page, problems } = await openApp();
    await page.evaluate(() => {
      const window_ = window as unknown as AppWindow;
      window_.__frames = [];
      window_.__app.speech.on('frame', ({ values }) => window_.__frames.push([...values]));
    });
    await page.click('#speak');
    expectMovingMouth(await page.evaluate(collectFrames));
    expectOwnOriginOnly(problems);
    await page.close();
  });

  it('hears the microphone through the capture worklet (liveCapture "worklet"), from its own origin', async () => {
    const { page, problems } = await openApp();
    await page.evaluate(async () => {
      const window_ = window as unknown as AppWindow;
      const { SpeechFace, microphoneSource } = window_.__app;
      const speech = await SpeechFace.create({ liveCapture: 'worklet' });
      window_.__app.speech = speech;
      window_.__frames = [];
      speech.on('frame', ({ values }) => window_.__frames.push([...values]));
      await speech.resume();
      await speech.connect(microphoneSource());
      let last: number | undefined;
      const render = (now: number): void => {
        speech.update(last === undefined ? 0 : (now - last) / 1000);
        last = now;
        requestAnimationFrame(render);
      };
      requestAnimationFrame(render);
    });
    expectMovingMouth(await page.evaluate(collectFrames));
    const worklet = assets.find((asset) => String(asset.info.sourceFilename).includes('captureWorklet.js'));
    expect(server.requests).toContain(`/${worklet?.name.split('?')[0]}`);
    expectOwnOriginOnly(problems);
    await page.close();
  });

  /** The app's page, once `create()` has resolved, watched for errors, warnings, Workers and foreign requests. */
  async function openApp(): Promise<{ page: Page; problems: AppProblems }> {
    const page = await browser.newPage();
    const problems: AppProblems = { ...watchPage(page, server.url), warnings: [], workers: [] };
    page.on('console', (message) => {
      if (message.type() === 'warning') problems.warnings.push(message.text());
    });
    page.on('worker', (worker) => problems.workers.push(worker.url()));
    await page.goto(server.url);
    await page.waitForFunction(() => 'speech' in ((window as { __app?: object }).__app ?? {}), undefined, {
      timeout: 90_000,
    });
    return { page, problems };
  }

  /** No error, no library warning (a Worker that failed to start warns), the Worker and every request from here. */
  function expectOwnOriginOnly(problems: AppProblems): void {
    expect(problems.errors, `not found: ${server.notFound.join(', ')}`).toEqual([]);
    expect(problems.warnings.filter((text) => text.startsWith('speechface:'))).toEqual([]);
    expect(problems.workers.length, 'Workers started').toBeGreaterThan(0);
    for (const url of problems.workers) expect(new URL(url).origin).toBe(new URL(server.url).origin);
    expect(problems.foreignRequests).toEqual([]);
  }
});

/**
 * On the page: the model frames until the mouth has opened wide and more than 25 frames came (conditions;
 * the 30 s guard only ends a run that never gets there, for the assertion to say so), then the source disconnected.
 * A model that opens at once (its sound starts with speech) must still give enough frames to judge.
 */
async function collectFrames(): Promise<Run> {
  const window_ = window as unknown as AppWindow;
  const { speech } = window_.__app;
  const opening = (values: number[]): number => (values[3] ?? 0) - (values[4] ?? 0) - (values[5] ?? 0);
  const end = performance.now() + 30_000;
  const minFrames = 25; // 1 s of model frames at 25 frames/s, more than expectMovingMouth's 10
  const done = (): boolean => window_.__frames.length > minFrames && Math.max(0, ...window_.__frames.map(opening)) > 40;
  while (!done() && performance.now() < end) await new Promise((resolve) => setTimeout(resolve, 50));
  await speech.disconnect();
  const frames = window_.__frames;
  return {
    jaw: frames.map((values) => values[3] ?? Number.NaN),
    finite: frames.every((values) => values.every(Number.isFinite)),
    widestMouth: Math.max(0, ...frames.map(opening)),
    mainThreadSessions: window_.__mainThreadSessions,
    mainThreadModel: typeof (speech.model as { run?: unknown }).run === 'function',
  };
}

/** Frames came, finite, the jaw not constant and the mouth open wide once; all from the Worker's model. */
function expectMovingMouth(run: Run): void {
  expect(run.jaw.length, 'model frames').toBeGreaterThan(10);
  expect(run.finite).toBe(true);
  expect(Math.max(...run.jaw) - Math.min(...run.jaw), 'range of open_jaw, MNS/1024').toBeGreaterThan(10);
  expect(run.widestMouth, 'widest mouth opening, MNS/1024').toBeGreaterThan(40);
  expect(run.mainThreadSessions, "onnxruntime sessions on the page's main thread").toBe(0);
  expect(run.mainThreadModel, 'the model runs on the main thread').toBe(false);
}

interface AppProblems extends PageProblems {
  /** Console warnings. */
  warnings: string[];
  /** URLs of the Workers the page started. */
  workers: string[];
}

interface Speech {
  on(event: 'frame', listener: (frame: { values: Float32Array }) => void): () => void;
  resume(): Promise<void>;
  connect(source: unknown): Promise<void>;
  disconnect(): Promise<void>;
  update(deltaSeconds: number): unknown;
  model: unknown;
}

interface AppWindow {
  __app: {
    speech: Speech;
    SpeechFace: { create(options?: { liveCapture?: 'worklet' | 'auto' }): Promise<Speech> };
    microphoneSource(): unknown;
  };
  __frames: number[][];
  __mainThreadSessions: number;
}
