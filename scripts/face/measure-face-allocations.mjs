// Bytes allocated per `update` by the default face and an ARKit avatar binding (speech changing every frame,
// a viseme, an expression and idle life on): a figure for docs and reviews, not a test.
// Run: node --expose-gc scripts/face/measure-face-allocations.mjs [repository root, default this one]
// Allocated = what every garbage collection freed + the heap's growth over the run (v8.GCProfiler).
import { resolve } from 'node:path';
import { GCProfiler } from 'node:v8';
import { createServer, createServerModuleRunner } from 'vite';

const root = resolve(process.argv[2] ?? new URL('../..', import.meta.url).pathname);
const FRAMES = Number(process.env.FRAMES ?? 20000);
const server = await createServer({
  configFile: false,
  root,
  logLevel: 'error',
  appType: 'custom',
  server: { middlewareMode: true, hmr: false, watch: null },
  optimizeDeps: { noDiscovery: true, include: [] },
});
const runner = createServerModuleRunner(server.environments.ssr, { hmr: false });
const { Mpeg4Face } = await runner.import('/src/face/Mpeg4Face.ts');
const { AvatarBinding } = await runner.import('/src/retarget/AvatarBinding.ts');
const { ARKIT_BLENDSHAPES } = await runner.import('/src/retarget/arkitShapes.ts');
const { loadTestAvatar } = await runner.import('/tests/unit/retarget/avatarFixture.ts');

function bytesPerFrame(face) {
  const speech = new Float32Array(69);
  face.setViseme(10, 1);
  face.setExpression('joy', 0.5, 0.3);
  const step = (i) => {
    speech[3] = 300 + 200 * Math.sin(i / 7);
    speech[5] = -speech[3];
    face.applyFaps(speech);
    face.update(1 / 60);
  };
  for (let i = 0; i < 500; i++) step(i);
  globalThis.gc();
  const profiler = new GCProfiler();
  profiler.start();
  const before = process.memoryUsage().heapUsed;
  for (let i = 0; i < FRAMES; i++) step(i);
  const after = process.memoryUsage().heapUsed;
  const { statistics } = profiler.stop();
  let freed = 0;
  for (const gc of statistics)
    freed += gc.beforeGC.heapStatistics.usedHeapSize - gc.afterGC.heapStatistics.usedHeapSize;
  return { bytesPerFrame: (freed + after - before) / FRAMES, collections: statistics.length };
}

const face = await Mpeg4Face.create({ idle: { seed: 1 } });
const avatar = AvatarBinding.fromObject(await loadTestAvatar(ARKIT_BLENDSHAPES), { idle: { seed: 1 } });
const results = {
  root,
  frames: FRAMES,
  Mpeg4Face: bytesPerFrame(face),
  'AvatarBinding (ARKit)': bytesPerFrame(avatar),
};
console.log(JSON.stringify(results, null, 2));
await server.close();
