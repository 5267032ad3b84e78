#!/usr/bin/env node
// `npx speechface analyze IN [--model M] [--format F] [--out FILE|DIR]`. The installed package (no src/) runs the
// built dist/cli.js; a source checkout runs src/cli/ through Vite's module runner (a dev dependency), never a stale
// build. Node's files and processes (ffmpeg) come from ./nodeIo.mjs.
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { createNodeIo } from './nodeIo.mjs';

async function loadCli() {
  const source = fileURLToPath(new URL('../src/cli/index.ts', import.meta.url));
  if (!existsSync(source)) return import(new URL('../dist/cli.js', import.meta.url).href);
  const { runnerImport } = await import('vite');
  const { module } = await runnerImport(source, { configFile: false, logLevel: 'error' });
  return module;
}

const { runCli } = await loadCli();
process.exitCode = await runCli(process.argv.slice(2), createNodeIo());
