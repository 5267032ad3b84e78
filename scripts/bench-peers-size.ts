// The size and start part of `npm run bench` (scripts/bench-peers.ts):
// - every file of the package build (vite.lib.config.ts, built into bench/.cache/size/dist/, not dist/), raw and
//   gzipped (level 9);
// - the library's JavaScript a user's app takes for each use, bundled the way that app's bundler would (Vite,
//   minified, tree-shaken, three and onnxruntime-web left out): the chunks loaded at start (the entry and what it
//   imports) and those loaded only when an option asks (dynamic imports), gzipped; the capture worklet and the
//   analysis Worker are files of their own, in the example app's table;
// - every file of the README's example app's production build: what its page may download (three.js and
//   onnxruntime-web's JS in its main chunk, the wasm, the models, the worklet, the Worker);
// - the time from navigation start to the first animated frame of the README's example app (built with Vite over
//   the same build, served from localhost with the strict CSP, a fresh page each time): the first frame of the
//   renderer's animation loop, which starts once the face and the model are loaded.
import { gzipSync } from 'node:zlib';
import { mkdirSync, readFileSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { build, type Plugin, type Rolldown } from 'vite';
import libraryConfig from '../vite.lib.config.ts';
import { REPOSITORY_ROOT, STRICT_CSP, launchChromium, startStaticServer } from '../tests/e2e/browser.ts';
import { SPEECH_SAMPLE } from '../tests/e2e/demoFixtures.ts';

const WORK = join(REPOSITORY_ROOT, 'bench/.cache/size');
const LIBRARY = join(WORK, 'dist');
const START_RUNS = 3;
const README_MARKER = "<!-- package-install.test.ts uses the next code block as its app's main.js -->";

/** The README's example app, the code block tests/e2e/package-install.test.ts builds. */
function readmeApp(): string {
  const readme = readFileSync(join(REPOSITORY_ROOT, 'README.md'), 'utf8');
  const code = /```js\n([\s\S]*?)```/.exec(readme.slice(Math.max(0, readme.indexOf(README_MARKER))))?.[1];
  if (!readme.includes(README_MARKER) || !code) throw new Error(`README.md has no example after "${README_MARKER}"`);
  return code;
}

export interface FileSize {
  file: string;
  bytes: number;
  gzipBytes: number;
}

export interface UseSize {
  use: string;
  imports: string;
  goalGzipBytes: number | null;
  /** Chunks loaded at start: the entry and its static imports. */
  startGzipBytes: number;
  startBytes: number;
  /** Chunks loaded only through a dynamic import (an option that asks for them). */
  lazy: FileSize[];
  /**
   * The source modules of the start chunks, largest first: path and minified bytes before gzip, from the same use
   * bundled from src/ (one chunk per module boundary, not the package build's shared chunks); all of them.
   */
  largestModules: { module: string; bytes: number }[];
}

export interface SizeReport {
  packageFiles: FileSize[];
  /** Every file of the README example app's production build (Vite): what its page may download. */
  exampleAppFiles: FileSize[];
  uses: UseSize[];
  firstAnimatedFrameMs: number[];
  firstFrameGoalMs: number;
}

const USES: readonly { use: string; imports: string[]; goalKB: number | null }[] = [
  {
    use: "the README's example (runtime + MPEG-4 face)",
    imports: ['Mpeg4Face', 'SpeechFace', 'bufferSource', 'createFaceLights'],
    goalKB: 60,
  },
  {
    use: "lip sync onto a user's avatar (runtime + AvatarBinding)",
    imports: ['SpeechFace', 'bufferSource', 'microphoneSource', 'AvatarBinding'],
    goalKB: 25,
  },
  { use: 'the runtime alone (FAP frames, no face)', imports: ['SpeechFace', 'microphoneSource'], goalKB: null },
];

function sizeOf(file: string, bytes: Uint8Array): FileSize {
  return { file, bytes: bytes.byteLength, gzipBytes: gzipSync(bytes, { level: 9 }).byteLength };
}

function filesUnder(dir: string): string[] {
  return readdirSync(dir).flatMap((name) => {
    const path = join(dir, name);
    return statSync(path).isDirectory() ? filesUnder(path) : [path];
  });
}

/** `imports` of `library` (dist/index.js or src/index.ts) bundled as a user's app would: its chunks by file name. */
async function bundleChunks(
  imports: readonly string[],
  name: string,
  library: string,
  plugins: Plugin[] = [],
): Promise<Map<string, Rolldown.OutputChunk>> {
  const entry = join(WORK, `${name}.js`);
  writeFileSync(entry, `export { ${imports.join(', ')} } from ${JSON.stringify(library)};\n`);
  const result = await build({
    configFile: false,
    logLevel: 'error',
    publicDir: false,
    plugins,
    build: {
      write: false,
      minify: true,
      target: 'es2022',
      lib: { entry, formats: ['es'], fileName: name },
      rollupOptions: { external: [/^three(\/.*)?$/, /^onnxruntime-web(\/.*)?$/] },
    },
  });
  const outputs = (Array.isArray(result) ? result : [result]) as Rolldown.RolldownOutput[];
  return new Map(
    outputs
      .flatMap((output) => output.output)
      .filter((item): item is Rolldown.OutputChunk => item.type === 'chunk')
      .map((chunk) => [chunk.fileName, chunk]),
  );
}

/** The chunks loaded at start: the entries and what they import statically. */
function startChunks(chunks: Map<string, Rolldown.OutputChunk>): Set<string> {
  const start = new Set<string>();
  const visit = (fileName: string): void => {
    if (start.has(fileName)) return;
    start.add(fileName);
    for (const imported of chunks.get(fileName)?.imports ?? []) if (chunks.has(imported)) visit(imported);
  };
  for (const chunk of chunks.values()) if (chunk.isEntry) visit(chunk.fileName);
  return start;
}

async function bundleUse(imports: readonly string[], name: string): Promise<Omit<UseSize, 'use' | 'goalGzipBytes'>> {
  const chunks = await bundleChunks(imports, name, join(LIBRARY, 'index.js'));
  const start = startChunks(chunks);
  const encode = (code: string): Uint8Array => new TextEncoder().encode(code);
  // The per-module breakdown from src/ (the package build's shipped-assets plugin, so that no model is inlined).
  const sourceChunks = await bundleChunks(
    imports,
    `${name}-src`,
    join(REPOSITORY_ROOT, 'src/index.ts'),
    (libraryConfig.plugins ?? []) as Plugin[],
  );
  const largestModules = [...startChunks(sourceChunks)]
    .flatMap((file) => Object.entries(sourceChunks.get(file)!.modules))
    .map(([id, module]) => ({ module: relative(REPOSITORY_ROOT, id.replace(/^\0/, '')), bytes: module.renderedLength }))
    .filter((module) => module.bytes > 0)
    .sort((a, b) => b.bytes - a.bytes);
  const startFiles = [...start].map((file) => sizeOf(file, encode(chunks.get(file)!.code)));
  return {
    imports: imports.join(', '),
    startBytes: startFiles.reduce((sum, file) => sum + file.bytes, 0),
    startGzipBytes: startFiles.reduce((sum, file) => sum + file.gzipBytes, 0),
    largestModules,
    lazy: [...chunks.values()]
      .filter((chunk) => !start.has(chunk.fileName))
      .map((c) => sizeOf(c.fileName, encode(c.code))),
  };
}

// The prelude the app imports before the README's code: marks the first animation-frame callback, which is the
// first frame of the renderer's animation loop (three.js runs it on requestAnimationFrame; nothing else in the app
// asks for animation frames, and the loop starts once the face and the model are loaded).
const FIRST_FRAME_PRELUDE = `const requestAnimationFrame = window.requestAnimationFrame.bind(window);
window.requestAnimationFrame = (callback) =>
  requestAnimationFrame((time) => {
    if (window.__firstAnimatedFrameMs === undefined) window.__firstAnimatedFrameMs = performance.now();
    callback(time);
  });
`;

async function exampleApp(): Promise<{ files: FileSize[]; firstAnimatedFrameMs: number[] }> {
  const app = join(WORK, 'app');
  rmSync(app, { recursive: true, force: true });
  mkdirSync(join(app, 'public'), { recursive: true });
  writeFileSync(
    join(app, 'index.html'),
    '<!doctype html>\n<html><head><meta charset="utf-8"><title>app</title><link rel="icon" href="data:,"></head>' +
      '<body><button id="speak">Speak</button><script type="module" src="./main.js"></script></body></html>\n',
  );
  // Its own package.json: the repository's says `"sideEffects": false`, which would drop the prelude.
  writeFileSync(join(app, 'package.json'), '{ "name": "bench-example-app", "private": true, "type": "module" }\n');
  writeFileSync(join(app, 'firstFrame.js'), FIRST_FRAME_PRELUDE);
  writeFileSync(join(app, 'main.js'), `import './firstFrame.js';\n${readmeApp()}`);
  writeFileSync(join(app, 'public/hello.wav'), readFileSync(SPEECH_SAMPLE));
  await build({
    configFile: false,
    root: app,
    logLevel: 'error',
    resolve: { alias: { speechface: join(LIBRARY, 'index.js') } },
    build: { outDir: join(app, 'dist'), emptyOutDir: true },
  });
  const files = filesUnder(join(app, 'dist'))
    .filter((path) => !path.endsWith('.wav'))
    .map((path) => sizeOf(relative(join(app, 'dist'), path), readFileSync(path)));
  const server = await startStaticServer(join(app, 'dist'), { 'content-security-policy': STRICT_CSP });
  const chromium = await launchChromium();
  const times: number[] = [];
  try {
    for (let run = 0; run < START_RUNS; run += 1) {
      const page = await chromium.browser.newPage();
      const errors: string[] = [];
      page.on('pageerror', (error) => errors.push(String(error)));
      page.on('console', (message) => {
        if (message.type() === 'error') errors.push(message.text());
      });
      await page.goto(server.url, { waitUntil: 'domcontentloaded', timeout: 120_000 });
      const handle = await page
        .waitForFunction(
          () => (window as unknown as { __firstAnimatedFrameMs?: number }).__firstAnimatedFrameMs,
          undefined,
          { timeout: 120_000 },
        )
        .catch((error: unknown) => {
          throw new Error(`the example app drew no frame: ${errors.join('; ') || String(error)}`);
        });
      times.push(Number(await handle.jsonValue()));
      await page.close();
    }
  } finally {
    await chromium.close();
    await server.close();
  }
  return { files, firstAnimatedFrameMs: times };
}

export async function measureSizesAndStart(): Promise<SizeReport> {
  rmSync(WORK, { recursive: true, force: true });
  mkdirSync(WORK, { recursive: true });
  await build({
    configFile: join(REPOSITORY_ROOT, 'vite.lib.config.ts'),
    logLevel: 'error',
    build: { outDir: LIBRARY, emptyOutDir: true },
  });
  const packageFiles = filesUnder(LIBRARY)
    .filter((path) => !path.endsWith('.map'))
    .map((path) => sizeOf(relative(LIBRARY, path), readFileSync(path)));
  const uses: UseSize[] = [];
  for (const [index, use] of USES.entries())
    uses.push({
      use: use.use,
      goalGzipBytes: use.goalKB === null ? null : use.goalKB * 1000,
      ...(await bundleUse(use.imports, `use${index}`)),
    });
  const app = await exampleApp();
  return {
    packageFiles,
    uses,
    exampleAppFiles: app.files,
    firstAnimatedFrameMs: app.firstAnimatedFrameMs,
    firstFrameGoalMs: 1500,
  };
}

/** A bundle's file name without its content hash. */
const shortName = (file: string): string =>
  file.replace(/(-(?=[\w-]{0,7}[A-Z0-9_])[\w-]{8})+\.(m?js|onnx|json|wasm)$/, '.$2');
const kB = (bytes: number): string => `${(bytes / 1000).toFixed(1)} kB`;

export function sizeTable(report: SizeReport): string {
  const lines = [
    '| use | imports | JS at start, minified (gzipped) | goal (gzipped) | loaded only when asked for (gzipped) |',
    '| --- | --- | --- | --- | --- |',
  ];
  for (const use of report.uses)
    lines.push(
      `| ${use.use} | \`${use.imports}\` | ${kB(use.startBytes)} (**${kB(use.startGzipBytes)}**) | ` +
        `${use.goalGzipBytes === null ? '–' : `≤ ${kB(use.goalGzipBytes)}`} | ` +
        `${use.lazy.map((file) => `${shortName(file.file)} ${kB(file.gzipBytes)}`).join(', ') || '–'} |`,
    );
  for (const use of report.uses)
    lines.push(
      '',
      `Start chunk of ${use.use}, by source module (minified bytes before gzip, bundled from src/): ` +
        use.largestModules.map((module) => `${module.module.replace(/^src\//, '')} ${kB(module.bytes)}`).join(', '),
    );
  const fileRow = (file: FileSize): string =>
    `| \`${shortName(file.file)}\` | ${kB(file.bytes)} | ${kB(file.gzipBytes)} |`;
  lines.push(
    '',
    "| file of the README example app's build (Vite, production) | bytes | gzipped |",
    '| --- | --- | --- |',
    ...report.exampleAppFiles.map(fileRow),
    '',
    '| file of the package build (`dist/`, unminified) | bytes | gzipped |',
    '| --- | --- | --- |',
    ...report.packageFiles.map(fileRow),
  );
  const sorted = [...report.firstAnimatedFrameMs].sort((a, b) => a - b);
  lines.push(
    '',
    `Page load → first animated frame of the README's example (localhost, ${sorted.length} fresh pages): ` +
      `median ${sorted[Math.floor(sorted.length / 2)]?.toFixed(0)} ms, ${sorted[0]?.toFixed(0)}–` +
      `${sorted[sorted.length - 1]?.toFixed(0)} ms (goal ≤ ${report.firstFrameGoalMs} ms)`,
  );
  return lines.join('\n');
}
