// bin/speechface.mjs in a source checkout runs src/cli/ through Vite: the CLI imports some modules lazily (the
// main thread's analysis), so the module loader must stay open until the command has finished.
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';

const root = new URL('../../../', import.meta.url).pathname;
const GRID_WAV = join(root, 'tests/fixtures/audio/grid-s1-bbaf3s.wav');

describe('bin/speechface.mjs from a source checkout', () => {
  it('analyzes a WAV file to finite FAP frames and exits 0', { timeout: 120_000 }, async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'speechface-bin-')), 'frames.json');
    await promisify(execFile)(
      process.execPath,
      [join(root, 'bin/speechface.mjs'), 'analyze', GRID_WAV, '--format', 'json', '--out', out],
      {
        cwd: root,
      },
    );
    const result = JSON.parse(readFileSync(out, 'utf8')) as { frameRateHz: number; frames: { values: number[] }[] };
    expect(result.frameRateHz).toBe(25);
    expect(result.frames.length).toBeGreaterThan(50);
    expect(result.frames.every((frame) => frame.values.every(Number.isFinite))).toBe(true);
  });
});
