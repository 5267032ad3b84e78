// README's "From the command line" snippet runs as written: each `npx speechface ...` line, its file names made in a
// scratch folder (speech.wav and clips/ from the GRID clip, take.mp4 by ffmpeg), gives the output it says.
// (`bake` writes the default head's glb and the audio beside it.)
import { execFileSync } from 'node:child_process';
import { copyFileSync, mkdirSync, mkdtempSync, readdirSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { expect, it, vi } from 'vitest';
import { createNodeIo } from '../../../bin/nodeIo.mjs';
import { runCli } from '../../../src/cli/runCli.ts';

vi.setConfig({ testTimeout: 60_000 });

const root = new URL('../../../', import.meta.url).pathname;
const GRID_WAV = join(root, 'tests/fixtures/audio/grid-s1-bbaf3s.wav');

function snippetCommands(): string[][] {
  const readme = readFileSync(join(root, 'README.md'), 'utf8');
  const section = readme.slice(readme.indexOf('### From the command line'));
  const block = /```sh\n([\s\S]*?)```/.exec(section)![1]!;
  return block
    .trim()
    .split('\n')
    .map((line) => line.replace(/#.*$/, '').trim().split(/\s+/));
}

it("runs the README's command-line snippet", async () => {
  const folder = mkdtempSync(join(tmpdir(), 'speechface-readme-cli-'));
  copyFileSync(GRID_WAV, join(folder, 'speech.wav'));
  mkdirSync(join(folder, 'clips'));
  copyFileSync(GRID_WAV, join(folder, 'clips', 'one.wav'));
  copyFileSync(GRID_WAV, join(folder, 'clips', 'two.wav'));
  execFileSync('ffmpeg', [
    ...['-v', 'error', '-f', 'lavfi', '-i', 'testsrc=size=64x48:rate=10:duration=3', '-i', GRID_WAV],
    ...['-c:v', 'mpeg4', '-c:a', 'aac', '-shortest', join(folder, 'take.mp4')],
  ]);
  const commands = snippetCommands();
  expect(commands.length).toBe(4);
  for (const [npx, name, ...args] of commands) {
    expect([npx, name]).toEqual(['npx', 'speechface']);
    // File names in the snippet are relative: here they are in the scratch folder.
    const inFolder = args.map((arg, i) => (i === 1 || args[i - 1] === '--out' ? join(folder, arg) : arg));
    const io = createNodeIo();
    let err = '';
    io.stderr = (text) => void (err += text);
    expect(await runCli(inFolder, io)).toBe(0);
    expect(err).toBe('');
  }
  const cues = JSON.parse(readFileSync(join(folder, 'speech.json'), 'utf8')) as { mouthCues: unknown[] };
  expect(cues.mouthCues.length).toBeGreaterThan(1);
  expect(readFileSync(join(folder, 'take.csv'), 'utf8')).toMatch(/^Timecode,BlendShapeCount,EyeBlinkLeft,/);
  expect(readdirSync(join(folder, 'visemes')).sort()).toEqual(['one.json', 'two.json']);
  // glTF binary: the magic "glTF", version 2; the audio beside it.
  expect(readFileSync(join(folder, 'talking.glb')).subarray(0, 4).toString('latin1')).toBe('glTF');
  expect(readFileSync(join(folder, 'talking.wav')).equals(readFileSync(GRID_WAV))).toBe(true);
});
