import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { runCli } from '../../../src/cli/runCli.ts';
import { captureIo } from './captureIo.ts';

const folder = mkdtempSync(join(tmpdir(), 'speechface-capture-io-'));

describe('captureIo', () => {
  it('collects what the CLI writes to standard output and standard error as text', async () => {
    const io = captureIo(join(folder, 'missing-default.json'));
    expect(await runCli(['--help'], io)).toBe(0);
    expect(await runCli(['no-such-command'], io)).toBe(2);
    expect(io.out).toContain('speechface');
    expect(io.err).toContain('speechface: ');
  });

  it('writes text and bytes to real files, and an extra member replaces its default', async () => {
    const io = captureIo('unused.json');
    await io.writeFile(join(folder, 'a.txt'), 'text');
    await io.writeFile(join(folder, 'b.bin'), new Uint8Array([1, 2, 3]));
    expect(readFileSync(join(folder, 'a.txt'), 'utf8')).toBe('text');
    expect([...readFileSync(join(folder, 'b.bin'))]).toEqual([1, 2, 3]);
    const writes: string[] = [];
    const quiet = captureIo('unused.json', { writeFile: async (path) => void writes.push(path) });
    await quiet.writeFile(join(folder, 'c.txt'), 'not written');
    expect(writes).toEqual([join(folder, 'c.txt')]);
  });
});
