#!/usr/bin/env node
// `npx speechface analyze IN.wav [--model M] [--format csv|json]`. The installed package (no src/) runs the built
// dist/cli.js; a source checkout runs src/cli/ through Vite's module runner (a dev dependency), never a stale build.
import { existsSync } from 'node:fs';
import { open, readFile, writeFile } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';

const root = fileURLToPath(new URL('..', import.meta.url));
const defaultModel = [`${root}public/models/default.json`, `${root}dist/models/default.json`].find((path) =>
  existsSync(path),
);
const io = {
  stdout: (text) => process.stdout.write(text),
  stderr: (text) => process.stderr.write(text),
  defaultModel: defaultModel ?? `${root}public/models/default.json`,
  readFile: async (path) => new Uint8Array(await readFile(path)),
  // The input WAV is read in blocks as it is analysed: bounded memory for hour-long files.
  openFile: async (path) => {
    const handle = await open(path, 'r');
    const { size } = await handle.stat();
    const read = async (position, length) => {
      const bytes = new Uint8Array(Math.max(0, Math.min(length, size - position)));
      for (let done = 0; done < bytes.length;) {
        const { bytesRead } = await handle.read(bytes, done, bytes.length - done, position + done);
        if (bytesRead === 0) return bytes.subarray(0, done);
        done += bytesRead;
      }
      return bytes;
    };
    return { size, read, close: () => handle.close() };
  },
  writeFile: (path, text) => writeFile(path, text),
};

async function loadCli() {
  const source = fileURLToPath(new URL('../src/cli/index.ts', import.meta.url));
  if (!existsSync(source)) return import(new URL('../dist/cli.js', import.meta.url).href);
  const { runnerImport } = await import('vite');
  const { module } = await runnerImport(source, { configFile: false, logLevel: 'error' });
  return module;
}

const { runCli } = await loadCli();
process.exitCode = await runCli(process.argv.slice(2), io);
