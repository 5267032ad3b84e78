import { readFile, writeFile } from 'node:fs/promises';
import type { CliIo } from '../../../src/cli/runCli.ts';

/** A CLI I/O whose standard output and error are collected as text. */
export type CapturedIo = CliIo & { out: string; err: string };

/**
 * The CLI's I/O on real files with its output captured in `out` and `err`: `defaultModel` is the sidecar used
 * when `--model` is not given; `extra` replaces or adds members (a no-op `writeFile`, `openFile`, `stderrIsTerminal`).
 */
export function captureIo(defaultModel: string, extra: Partial<CliIo> = {}): CapturedIo {
  const io: CapturedIo = {
    out: '',
    err: '',
    stdout: (text) => void (io.out += text),
    stderr: (text) => void (io.err += text),
    defaultModel,
    readFile: async (path) => new Uint8Array(await readFile(path)),
    writeFile: (path, content) => writeFile(path, content),
    ...extra,
  };
  return io;
}
