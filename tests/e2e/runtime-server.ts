// Shared set-up of the runtime's browser tests: a Vite dev server over the repository (the test page imports the
// library's sources) that may also serve temporary files through /@fs/, and the deterministic energy→jaw model.
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createServer, type ViteDevServer } from 'vite';
import { REPOSITORY_ROOT } from './browser.ts';

/**
 * `root`: the tree to serve, default this repository (benchmarks serve a copy of another commit beside it; its
 * pre-bundled dependencies then go to its own cache directory).
 */
export async function startRuntimeServer(root = REPOSITORY_ROOT): Promise<{ url: string; server: ViteDevServer }> {
  const server = await createServer({
    configFile: false,
    root,
    ...(root !== REPOSITORY_ROOT ? { cacheDir: join(root, '.vite-cache') } : {}),
    logLevel: 'error',
    // No HMR and no file watcher: an edit to a source file while a test runs must not reload the page under it, and
    // watching the repository root (training/.venv: tens of thousands of files) costs seconds and can exhaust inotify.
    server: { port: 0, host: '127.0.0.1', hmr: false, watch: null, fs: { allow: [root, REPOSITORY_ROOT, tmpdir()] } },
    // Pre-bundled at start, so the first page load does not discover it and reload.
    optimizeDeps: { include: ['onnxruntime-web/wasm'], entries: ['tests/e2e/runtime-page.html'] },
  });
  await server.listen();
  const url = server.resolvedUrls?.local[0];
  if (!url) throw new Error('the runtime test server did not report a local URL');
  return { url, server };
}

/** The URL path under which the dev server serves an absolute file path. */
export function servedPath(path: string): string {
  return `/@fs${path}`;
}

/**
 * The deterministic energy→jaw model (tests/fixtures/models/energy-jaw.{json,onnx}, written by
 * scripts/make-test-fixtures.py): the default features, and a jaw (FAP 3) that opens by 400·sigmoid((E + 45 dB) / 4 dB)
 * for the centre frame's energy E in dBFS, every other FAP 0. The sidecar's path.
 */
export const ENERGY_JAW_MODEL = join(REPOSITORY_ROOT, 'tests/fixtures/models/energy-jaw.json');
