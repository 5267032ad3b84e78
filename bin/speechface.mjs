#!/usr/bin/env node
// `npx speechface analyze IN [--model M] [--format F] [--out FILE|DIR]`. The installed package (no src/) runs the
// built dist/cli.js; a source checkout runs src/cli/ through Vite's module runner (a dev dependency), never a stale
// build. Node's files and processes (ffmpeg) come from ./nodeIo.mjs.
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { setFlagsFromString } from 'node:v8';
import { createNodeIo } from './nodeIo.mjs';

// onnxruntime-web is a 15 MB WebAssembly module, of which a model this size runs a few kernels. V8's optimising
// tier would compile what it runs again (in the background, but on the same cores) and keeps the process busy for
// most of a second after start; its baseline compiler alone (Liftoff) halves the start-up CPU and memory of a short
// clip (scripts/bench-offline.mjs), and the sequence model's inference is a small share of a long file's time. Set
// before onnxruntime-web loads (loadCli imports it).
setFlagsFromString('--liftoff-only');

/** The CLI module and what to release after it ran: a source checkout keeps Vite's server open until then, because
 * the CLI imports some of its modules lazily (a closed module runner cannot load them). */
async function loadCli() {
  const source = fileURLToPath(new URL('../src/cli/index.ts', import.meta.url));
  if (!existsSync(source)) return { cli: await import(new URL('../dist/cli.js', import.meta.url).href), close() {} };
  const { createServer } = await import('vite');
  const server = await createServer({
    configFile: false,
    logLevel: 'error',
    appType: 'custom',
    server: { middlewareMode: true, hmr: false, watch: null, ws: false },
    optimizeDeps: { noDiscovery: true, include: [] },
  });
  return { cli: await server.ssrLoadModule(source), close: () => server.close() };
}

const { cli, close } = await loadCli();
try {
  process.exitCode = await cli.runCli(process.argv.slice(2), createNodeIo());
} finally {
  await close();
}
