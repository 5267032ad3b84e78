// Node's file system and processes for the CLI (src/cli/runCli.ts takes them as `CliIo`, so it stays
// platform-free). bin/speechface.mjs runs with these; the CLI tests use them too.
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { mkdir, open, readdir, readFile, stat, writeFile } from 'node:fs/promises';
import { dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = fileURLToPath(new URL('..', import.meta.url));

/** Keeps the end of a process's standard error: enough for its last message, bounded for a chatty one. */
const STDERR_KEEP_CHARS = 4000;

/**
 * Starts `command` with `args` (no shell). `env`: the environment (tests pass one without ffmpeg on PATH).
 * @returns {import('../src/cli/ffmpegAudio.ts').RunningProcess}
 */
export function runProcess(command, args, env = process.env) {
  const child = spawn(command, args, { stdio: ['ignore', 'pipe', 'pipe'], env });
  let stderr = '';
  child.stderr.setEncoding('utf8');
  child.stderr.on('data', (text) => (stderr = (stderr + text).slice(-STDERR_KEEP_CHARS)));
  const exited = new Promise((resolve, reject) => {
    child.once('error', reject); // ENOENT: not on PATH
    child.once('close', (exitCode) => resolve({ exitCode, stderr }));
  });
  exited.catch(() => undefined); // observed by the caller; never an unhandled rejection
  return { stdout: child.stdout, exited, kill: () => void child.kill() };
}

/** The CLI's I/O on this machine. */
export function createNodeIo({ env = process.env } = {}) {
  // The shipped models: public/models in a source checkout, dist/models in the installed package. Without --model
  // the CLI loads the playback kind's default from here (src/cli/runCli.ts, cliModelPath).
  const modelsFolder = [`${root}public/models`, `${root}dist/models`].find((path) => existsSync(path));
  return {
    stdout: (text) => void process.stdout.write(text),
    stderr: (text) => void process.stderr.write(text),
    stderrIsTerminal: process.stderr.isTTY === true,
    modelsFolder: modelsFolder ?? `${root}public/models`,
    readFile: async (path) => new Uint8Array(await readFile(path)),
    // The input is read in blocks as it is analysed: bounded memory for hour-long files.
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
    writeFile: async (path, text) => {
      await mkdir(dirname(path), { recursive: true });
      await writeFile(path, text);
    },
    listDirectory: async (path) => {
      const info = await stat(path).catch(() => undefined);
      return info?.isDirectory() ? readdir(path) : undefined;
    },
    runProcess: (command, args) => runProcess(command, args, env),
  };
}
