// The avatar snippets of README.md ("A VRM, with three-vrm") and docs/api-face.md (Ready Player Me, VRM) run as
// written in Chromium, each after the README app's set-up (renderer, scene, camera, clock, the default model), on
// the files of tests/fixtures/avatars/ served at the URLs the snippets name, loaded by three-vrm's VRMLoaderPlugin.
// A GRID clip is then played through bufferSource: the mouth opens through the VRM's expressions (read back from
// the mesh after the snippet's own vrm.update()), is shut at rest, and the VRM's head bone never moves.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { BrowserContext } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { createServer, type ViteDevServer } from 'vite';
import { REPOSITORY_ROOT, launchChromium, watchPage } from './browser.ts';

const MARKER = '<!-- tests/e2e/avatar-snippets.test.ts runs the next code block';

/** The ```js blocks after each marker of a Markdown file, in order. */
function snippets(file: string): string[] {
  const text = readFileSync(join(REPOSITORY_ROOT, file), 'utf8');
  const blocks: string[] = [];
  for (let at = text.indexOf(MARKER); at >= 0; at = text.indexOf(MARKER, at + 1)) {
    const block = /```js\n([\s\S]*?)```/.exec(text.slice(at))?.[1];
    if (!block) throw new Error(`${file}: no \`\`\`js block after the avatar-snippets marker`);
    blocks.push(block);
  }
  return blocks;
}

/** The README app's set-up, which the snippets continue (as the README's own example writes it). */
const PRELUDE = `import * as THREE from 'three';
import { SpeechFace, bufferSource, createFaceLights } from 'speechface';
const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setSize(240, 240);
document.body.append(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(25, 1, 0.01, 10);
camera.position.set(0, 1.5, 1.2);
scene.add(createFaceLights());
const speech = await SpeechFace.create({ model: '/models/default.json' });
const clock = new THREE.Clock();
`;
/** What the test reads: the snippet's own names. */
const EPILOGUE = `
window.snippet = { avatar, vrm: typeof vrm === 'undefined' ? null : vrm, speech, bufferSource };
`;

interface Case {
  name: string;
  code: string;
  /** The URL the snippet loads → the fixture served there. */
  url: string;
  fixture: string;
  /** The morph target (the fixture's name) that an open vowel opens. */
  openMorph: string;
  convention: string;
}

const [readmeVrm] = snippets('README.md');
const [apiRpm, apiVrm] = snippets('docs/api-face.md');
const CASES: Case[] = [
  {
    name: "README's VRM snippet on a VRM 1.0 file",
    code: readmeVrm!,
    url: '/my-avatar.vrm',
    fixture: 'vrm1-face.vrm',
    openMorph: 'MTH_A',
    convention: 'vrm1',
  },
  {
    name: "docs/api-face.md's VRM snippet on a VRM 0.x file",
    code: apiVrm!,
    url: '/avatars/avatar.vrm',
    fixture: 'vrm0-face.vrm',
    openMorph: 'MTH_A',
    convention: 'vrm0',
  },
  {
    name: "docs/api-face.md's Ready Player Me snippet on an ARKit + viseme glTF",
    code: apiRpm!,
    url: '/avatars/readyplayerme.glb',
    fixture: 'arkit-visemes-face.glb',
    openMorph: 'viseme_aa',
    convention: 'arkit',
  },
];

declare global {
  interface Window {
    snippet: {
      avatar: import('../../src/index.ts').AvatarBinding;
      vrm: import('@pixiv/three-vrm').VRM | null;
      speech: import('../../src/index.ts').SpeechFace;
      bufferSource: typeof import('../../src/index.ts').bufferSource;
    };
  }
}

describe('the avatar snippets of the README and docs/api-face.md in Chromium', () => {
  let server: ViteDevServer;
  let url: string;
  let browser: BrowserContext;
  let close: () => Promise<void>;

  beforeAll(async () => {
    server = await createServer({
      configFile: false,
      root: REPOSITORY_ROOT,
      logLevel: 'error',
      resolve: { alias: { speechface: join(REPOSITORY_ROOT, 'src/index.ts') } },
      // No HMR and no file watcher (a shared tree's edit must not reload a page mid-test); the library transformed
      // before the first page.
      server: { port: 0, host: '127.0.0.1', hmr: false, watch: null, warmup: { clientFiles: ['./src/index.ts'] } },
      // Pre-bundled at start, so the first page does not discover them and reload.
      optimizeDeps: {
        include: ['three', 'three/addons/loaders/GLTFLoader.js', '@pixiv/three-vrm', 'onnxruntime-web/wasm'],
        entries: ['src/index.ts'],
      },
      plugins: [
        {
          name: 'avatar-snippet',
          // One module per case, '/@avatar-snippet-N.js': the prelude, case N's snippet, the epilogue.
          resolveId: (id) => (/^\/@avatar-snippet-\d+\.js$/.test(id) ? `\0${id.slice(2)}` : undefined),
          load(id) {
            const index = /^\0avatar-snippet-(\d+)\.js$/.exec(id)?.[1];
            return index === undefined ? undefined : PRELUDE + CASES[Number(index)]!.code + EPILOGUE;
          },
          configureServer(dev) {
            dev.middlewares.use((request, response, next) => {
              const page = /^\/snippet-(\d+)\.html$/.exec(request.url ?? '')?.[1];
              const avatar = CASES.find((testCase) => testCase.url === request.url);
              if (page !== undefined) {
                response.setHeader('Content-Type', 'text/html; charset=utf-8');
                response.end(
                  '<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">' +
                    '<title>avatar snippet</title></head>' +
                    `<body><script type="module" src="/@avatar-snippet-${page}.js"></script></body></html>`,
                );
              } else if (avatar) {
                response.setHeader('Content-Type', 'model/gltf-binary');
                response.end(readFileSync(join(REPOSITORY_ROOT, 'tests/fixtures/avatars', avatar.fixture)));
              } else next();
            });
          },
        },
      ],
    });
    await server.listen();
    url = server.resolvedUrls!.local[0]!.replace(/\/$/, '');
    ({ browser, close } = await launchChromium());
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  it.each(CASES)(
    '$name: the mouth opens with the speech, rests shut, and bones stay',
    async (testCase) => {
      const page = await browser.newPage();
      const problems = watchPage(page, url);
      const missing: string[] = [];
      page.on('response', (response) => void (response.status() >= 400 && missing.push(response.url())));
      await page.goto(`${url}/snippet-${CASES.indexOf(testCase)}.html`, {
        waitUntil: 'domcontentloaded',
        timeout: 120_000,
      });
      await Promise.race([
        page.waitForFunction(() => window.snippet !== undefined, undefined, { timeout: 240_000 }),
        new Promise((_, reject) => page.once('pageerror', reject)),
      ]);
      const result = await page.evaluate(
        async ({ openMorph, wavUrl }) => {
          const { avatar, vrm, speech, bufferSource } = window.snippet;
          type Morphed = { morphTargetDictionary?: Record<string, number>; morphTargetInfluences?: number[] };
          const meshes: Morphed[] = [];
          avatar.root.traverse((object) => {
            if ((object as Morphed).morphTargetDictionary) meshes.push(object as Morphed);
          });
          /** The largest influence of a morph target over the meshes that have it. */
          const read = (name: string): number =>
            Math.max(
              ...meshes
                .filter((mesh) => mesh.morphTargetDictionary![name] !== undefined)
                .map((mesh) => mesh.morphTargetInfluences![mesh.morphTargetDictionary![name]!]!),
            );
          const head = vrm?.humanoid.getRawBoneNode('head') ?? null;
          const restHead = head?.quaternion.clone();
          const nextFrame = (): Promise<void> => new Promise((resolve) => requestAnimationFrame(() => resolve()));
          let atRest = 0;
          for (let i = 0; i < 20; i++) {
            await nextFrame(); // after the snippet's own loop (registered first) has run for this frame
            atRest = Math.max(atRest, read(openMorph));
          }
          let ended = false;
          speech.on('sourceend', () => (ended = true));
          await speech.resume();
          await speech.connect(bufferSource(wavUrl));
          let speaking = 0;
          let jawOpen = 0;
          let headTurn = 0;
          for (let frames = 0; !ended && frames < 5000; frames++) {
            await nextFrame();
            speaking = Math.max(speaking, read(openMorph));
            if (meshes.some((mesh) => mesh.morphTargetDictionary!.jawOpen !== undefined)) {
              jawOpen = Math.max(jawOpen, read('jawOpen'));
            }
            if (head && restHead) headTurn = Math.max(headTurn, head.quaternion.angleTo(restHead));
          }
          return { atRest, speaking, jawOpen, headTurn, ended, convention: avatar.convention, mouth: avatar.mouth };
        },
        { openMorph: testCase.openMorph, wavUrl: '/tests/fixtures/audio/grid-s1-bbaf3s.wav' },
      );
      await page.close();
      console.log(`${testCase.name}: ${JSON.stringify(result)}`);
      expect(missing).toEqual([]);
      expect(problems).toEqual({ errors: [], foreignRequests: [] });
      expect(result.ended).toBe(true);
      expect(result.convention).toBe(testCase.convention);
      expect(result.mouth).toBe('visemes');
      expect(result.atRest).toBe(0);
      expect(result.speaking).toBeGreaterThan(0.2);
      expect(result.jawOpen).toBe(0); // the Ready Player Me head speaks on its visemes only
      expect(result.headTurn).toBeLessThan(1e-6); // idle head motion is not written into a VRM's bones
    },
    300_000,
  ); // about 15 s on an idle machine; loading the library and onnxruntime takes minutes at load 25
});
