// What a user gets is within FAP_LIMITS: analyzeAudio's frames and the CLI's rows are the network's frames (the
// ones the parity goldens compare with Python) clamped per FAP by clampToFapLimits, on models whose raw frames go
// past the limits (the random-weight fixtures, and the shipped paper model before FAP 18 was widened).
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it, vi } from 'vitest';
import { decodeWav, encodeWav } from '../../../src/audio/wavFile.ts';
import { runCli, type CliIo } from '../../../src/cli/runCli.ts';
import { clampToFapLimits, FAP_LIMITS } from '../../../src/fap/fapLimits.ts';
import { analyzeAudio, analyzeRawAudio } from '../../../src/inference/analyzeAudio.ts';
import type { ModelFrame } from '../../../src/inference/fapStream.ts';
import { loadModel, type LoadedModel } from '../../../src/inference/loadModel.ts';

vi.setConfig({ testTimeout: 60_000 });

const ROOT = new URL('../../../', import.meta.url).pathname;
const GRID_WAV = join(ROOT, 'tests/fixtures/audio/grid-s1-bbaf3s.wav');
const MODELS = {
  'random-default': join(ROOT, 'tests/fixtures/models/random-default.json'),
  'random-paper': join(ROOT, 'tests/fixtures/models/random-paper.json'),
  'shipped paper': join(ROOT, 'public/models/paper.json'),
} as const;

const models: Record<string, LoadedModel> = {};
beforeAll(async () => {
  for (const [name, path] of Object.entries(MODELS)) {
    const sidecar = JSON.parse(readFileSync(path, 'utf8')) as { modelFile: string };
    models[name] = await loadModel({ sidecar, onnx: readFileSync(join(path, '..', sidecar.modelFile)) });
  }
});
afterAll(async () => {
  for (const model of Object.values(models)) await model.dispose();
});

/** The GRID clip, then the same clip hard-clipped at 4× gain: speech and a signal far from the training data. */
function signals(): { label: string; samples: Float32Array; sampleRateHz: number }[] {
  const { samples, sampleRateHz } = decodeWav(readFileSync(GRID_WAV));
  const clipped = samples.map((value) => Math.max(-1, Math.min(1, 4 * value)));
  return [
    { label: 'GRID clip', samples, sampleRateHz },
    { label: 'clipped GRID clip', samples: clipped, sampleRateHz },
  ];
}

/** Values of the model's FAPs outside FAP_LIMITS. */
function outside(frames: readonly ModelFrame[], faps: readonly number[]): number {
  let count = 0;
  for (const frame of frames)
    for (const fap of faps) {
      const [low, high] = FAP_LIMITS[fap]!;
      if (!(frame.values[fap]! >= low && frame.values[fap]! <= high)) count += 1;
    }
  return count;
}

describe.each(Object.keys(MODELS))('the frames a user gets from %s', (name) => {
  it('analyzeAudio: within FAP_LIMITS and equal to clampToFapLimits of the raw frames', async () => {
    const model = models[name]!;
    const faps = model.sidecar.output.faps;
    let rawOutside = 0;
    for (const { label, samples, sampleRateHz } of signals()) {
      const raw = await analyzeRawAudio(model, samples, sampleRateHz);
      const frames = await analyzeAudio(model, samples, sampleRateHz);
      rawOutside += outside(raw, faps);
      console.log(`${name}, ${label}: ${outside(raw, faps)} of ${raw.length * faps.length} raw values outside`);
      expect(outside(frames, faps)).toBe(0);
      expect(frames.length).toBe(raw.length);
      frames.forEach((frame, n) => {
        const expected = clampToFapLimits(Float32Array.from(raw[n]!.values));
        expect(frame.time).toBe(raw[n]!.time);
        for (const fap of faps) expect(frame.values[fap]).toBe(expected[fap]);
      });
    }
    // The random models' raw frames pass the limits, so the clamp is exercised (the shipped paper model's no longer do).
    if (name !== 'shipped paper') expect(rawOutside).toBeGreaterThan(0);
    else expect(rawOutside).toBe(0);
  });
});

describe('the CLI', () => {
  it('prints rows within FAP_LIMITS, equal to clampToFapLimits of the raw frames', async () => {
    const model = models['random-paper']!;
    const faps = model.sidecar.output.faps;
    const [, clipped] = signals();
    const raw = await analyzeRawAudio(model, clipped!.samples, clipped!.sampleRateHz);
    expect(outside(raw, faps)).toBeGreaterThan(0);
    const wav = join(mkdtempSync(join(tmpdir(), 'speechface-clamp-')), 'clipped.wav');
    writeFileSync(wav, encodeWav(clipped!.samples, clipped!.sampleRateHz, { bitsPerSample: -32 }));
    let out = '';
    const io: CliIo = {
      stdout: (text) => void (out += text),
      stderr: () => undefined,
      defaultModel: MODELS['random-paper'],
      readFile: async (path) => new Uint8Array(readFileSync(path)),
      writeFile: async () => undefined,
    };
    expect(await runCli(['analyze', wav, '--model', MODELS['random-paper']], io)).toBe(0);
    const [, ...rows] = out.trimEnd().split('\n');
    expect(rows.length).toBe(raw.length);
    rows.forEach((row, n) => {
      const values = row.split(',').map(Number).slice(1);
      const expected = clampToFapLimits(Float32Array.from(raw[n]!.values));
      values.forEach((value, k) => {
        const [low, high] = FAP_LIMITS[faps[k]!]!;
        expect(value).toBeGreaterThanOrEqual(low);
        expect(value).toBeLessThanOrEqual(high);
        expect(Math.abs(value - expected[faps[k]!]!)).toBeLessThanOrEqual(1e-3); // the CSV rounds to 1e-4
      });
    });
  });
});
