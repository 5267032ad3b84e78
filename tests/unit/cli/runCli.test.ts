import { readFile, writeFile } from 'node:fs/promises';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { encodeWav } from '../../../src/audio/wavFile.ts';
import { runCli, type CliIo } from '../../../src/cli/runCli.ts';
import { parseArguments } from '../../../src/cli/parseArguments.ts';
import { analyzeAudio } from '../../../src/inference/analyzeAudio.ts';
import { loadModel } from '../../../src/inference/loadModel.ts';
import { frameStatistics, identityNormalizer } from '../inference/helpers/testFeatures.ts';
import { tinyModel } from '../inference/helpers/tinyModels.ts';

// The first test exports the tiny models with Python (a few seconds).
vi.setConfig({ testTimeout: 30_000 });

const folder = mkdtempSync(join(tmpdir(), 'speechface-cli-'));

/** Writes the tiny model's files and a 1.1 s stereo 24-bit WAV at 22.05 kHz; returns their paths. */
async function fixtures(): Promise<{ model: string; wav: string; samples: Float32Array }> {
  const { sidecar, onnx } = tinyModel('tiny-direct');
  await writeFile(join(folder, 'tiny-direct.json'), JSON.stringify(sidecar));
  await writeFile(join(folder, 'tiny-direct.onnx'), onnx);
  const frames = 24_255;
  const stereo = new Float32Array(frames * 2);
  const mono = new Float32Array(frames);
  for (let i = 0; i < frames; i += 1) {
    const value = (i % 8000 < 4000 ? 0.4 : 0.01) * Math.sin(i / 9);
    stereo[2 * i] = value;
    stereo[2 * i + 1] = value;
    mono[i] = value;
  }
  await writeFile(join(folder, 'in.wav'), encodeWav(stereo, 22050, { channels: 2, bitsPerSample: 24 }));
  return { model: join(folder, 'tiny-direct.json'), wav: join(folder, 'in.wav'), samples: mono };
}

function capture(): CliIo & { out: string; err: string } {
  const io = {
    out: '',
    err: '',
    stdout: (text: string) => void (io.out += text),
    stderr: (text: string) => void (io.err += text),
    defaultModel: join(folder, 'missing-default.json'),
    readFile: async (path: string) => new Uint8Array(await readFile(path)),
    writeFile: (path: string, text: string) => writeFile(path, text),
    analyzeOptions: { features: { features: frameStatistics(160, 80), normalizer: identityNormalizer } },
  };
  return io;
}

describe('speechface analyze', () => {
  it('writes a CSV header then one row per model frame, equal to analyzeAudio', async () => {
    const { model, wav } = await fixtures();
    const io = capture();
    expect(await runCli(['analyze', wav, '--model', model], io)).toBe(0);
    const [header, ...rows] = io.out.trimEnd().split('\n');
    expect(header).toBe('time,fap3,fap4,fap5');
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const loaded = await loadModel({ sidecar, onnx });
    const { samples } = (await import('../../../src/audio/wavFile.ts')).decodeWav(await readFile(wav));
    const expected = await analyzeAudio(loaded, samples, 22050, io.analyzeOptions);
    expect(rows.length).toBe(expected.length);
    expect(rows.length).toBe(Math.ceil((24_255 / 22050) * 25)); // 28 frames at 25 fps
    rows.forEach((row, n) => {
      const [time, ...values] = row.split(',').map(Number);
      expect(time).toBeCloseTo(n / 25, 6);
      values.forEach((value, k) => expect(value).toBeCloseTo(expected[n]!.values[[3, 4, 5][k]!]!, 3));
    });
    await loaded.dispose();
  });

  it('writes JSON with the FAP numbers and frames', async () => {
    const { model, wav } = await fixtures();
    const io = capture();
    expect(await runCli(['analyze', wav, `--model=${model}`, '--format', 'json'], io)).toBe(0);
    const json = JSON.parse(io.out) as { faps: number[]; frameRateHz: number; frames: { values: number[] }[] };
    expect(json.faps).toEqual([3, 4, 5]);
    expect(json.frameRateHz).toBe(25);
    expect(json.frames.length).toBe(28);
    expect(json.frames.every((frame) => frame.values.length === 3 && frame.values.every(Number.isFinite))).toBe(true);
  });

  it('reports a missing input on stderr with exit code 1', async () => {
    const { model } = await fixtures();
    const io = capture();
    expect(await runCli(['analyze', join(folder, 'nope.wav'), '--model', model], io)).toBe(1);
    expect(io.err).toMatch(/UNSUPPORTED_INPUT: the input .*nope\.wav does not exist/);
    expect(io.out).toBe('');
  });

  it('reports a missing default model with MODEL_LOAD_FAILED', async () => {
    const { wav } = await fixtures();
    const io = capture();
    expect(await runCli(['analyze', wav], io)).toBe(1);
    expect(io.err).toMatch(/MODEL_LOAD_FAILED: the model sidecar .*missing-default\.json does not exist/);
  });

  it('exits 2 with the usage on a bad option', async () => {
    const io = capture();
    expect(await runCli(['analyze', 'x.wav', '--format', 'xml'], io)).toBe(2);
    expect(io.err).toMatch(/--format is "xml"; choose csv or json/);
    expect(io.err).toMatch(/Usage: speechface analyze/);
  });

  it('parses NAME.onnx as a model and rejects a second input', () => {
    expect(parseArguments(['analyze', 'a.wav', '--model', 'm.onnx'])).toMatchObject({ model: 'm.onnx' });
    expect(() => parseArguments(['analyze', 'a.wav', 'b.wav'])).toThrow(/one input file only/);
  });
});
