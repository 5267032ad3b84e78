import { readFile } from 'node:fs/promises';
import { copyFileSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, dirname, join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { decodeWav } from '../../../src/audio/wavFile.ts';
import { runCli } from '../../../src/cli/runCli.ts';
import { parseArguments } from '../../../src/cli/parseArguments.ts';
import { createFapValues } from '../../../src/fap/fapFrame.ts';
import { clampToFapLimits } from '../../../src/fap/fapLimits.ts';
import { analyzeAudio } from '../../../src/inference/analyzeAudio.ts';
import { DEFAULT_MODEL_NAMES } from '../../../src/inference/modelChoice.ts';
import { loadModel } from '../../../src/inference/loadModel.ts';
import { captureIo } from './captureIo.ts';

const folder = mkdtempSync(join(tmpdir(), 'speechface-cli-'));
const root = new URL('../../../', import.meta.url).pathname;
// The training package's fixture model (random weights, real sidecar) and a real GRID s1 clip (16 kHz mono).
const MODEL = join(root, 'tests/fixtures/models/random-default.json');
const PAPER_MODEL = join(root, 'tests/fixtures/models/random-paper.json');
const GRID_WAV = join(root, 'tests/fixtures/audio/grid-s1-bbaf3s.wav');
// The same clip at 44.1 kHz, stereo, 24-bit: resampling, mixdown and 24-bit reading all take part.
const GRID_44K_WAV = join(root, 'tests/fixtures/audio/grid-s1-bbaf3s-44k-stereo-24bit.wav');

/** The Python reference runtime's FAP tracks (`predict_faps`), written by scripts/make-test-fixtures.py. */
interface ReferenceTrack {
  /** Paths from the repository root. */
  model: string;
  input: string;
  /** `[frames]`, s from the first sample. */
  times: number[];
  faps: number[];
  /** `[frames, faps]`, FAP units. */
  values: number[][];
}
const REFERENCE = JSON.parse(readFileSync(join(root, 'tests/fixtures/golden/cli-reference.json'), 'utf8')) as {
  cases: ReferenceTrack[];
};

/** The reference's tracks of the shipped models (public/models/) on the GRID clip. */
const SHIPPED_CASES = REFERENCE.cases.filter((track) => track.model.startsWith('public/models/'));

function referenceTrack(model: string, input: string): ReferenceTrack {
  const found = REFERENCE.cases.find((track) => join(root, track.model) === model && join(root, track.input) === input);
  if (!found) throw new Error(`no reference track for ${model} on ${input}: run scripts/make-test-fixtures.py`);
  return found;
}

const capture = () => captureIo(join(folder, 'missing-default.json'));

function parseCsv(text: string): { header: string[]; rows: number[][] } {
  const [header, ...rows] = text.trimEnd().split('\n');
  return { header: header!.split(','), rows: rows.map((row) => row.split(',').map(Number)) };
}

describe('speechface analyze', () => {
  it('writes a CSV header then one row per model frame, equal to analyzeAudio', async () => {
    const io = capture();
    expect(await runCli(['analyze', GRID_WAV, '--model', MODEL], io)).toBe(0);
    const { header, rows } = parseCsv(io.out);
    const sidecar = JSON.parse(await readFile(MODEL, 'utf8')) as { streaming?: { modelFile: string } };
    const model = await loadModel({
      sidecar,
      onnx: await readFile(MODEL.replace('.json', '.onnx')),
      // as the CLI loads it: with its streaming model, when the sidecar names one
      ...(sidecar.streaming
        ? { streamingOnnx: await readFile(join(dirname(MODEL), sidecar.streaming.modelFile)) }
        : {}),
    });
    expect(header).toEqual(['time', ...model.sidecar.output.faps.map((fap) => `fap${fap}`)]);
    const { samples, sampleRateHz } = decodeWav(await readFile(GRID_WAV));
    const expected = await analyzeAudio(model, samples, sampleRateHz);
    expect(rows.length).toBe(Math.ceil((samples.length / sampleRateHz) * model.sidecar.output.frameRateHz - 1e-9));
    expect(rows.length).toBe(expected.length);
    rows.forEach(([time, ...values], n) => {
      expect(time).toBeCloseTo(n / model.sidecar.output.frameRateHz, 6);
      values.forEach((value, k) =>
        expect(Math.abs(value - expected[n]!.values[model.sidecar.output.faps[k]!]!)).toBeLessThan(1e-4),
      );
    });
    await model.dispose();
  }, 60_000); // generous: the file's first test also starts onnxruntime-web, seconds on a loaded machine

  // Tolerance: at the model's rate (no resampling) both runtimes agree to float32 rounding, and the CSV rounds to
  // 1e-4; resampled input goes through different (both anti-aliased) resamplers, scipy's resample_poly and ours,
  // which differ by ~1e-3 of full scale near the band edge: 0.1 FAP units on values of ±200 allows for it.
  // The paper preset resamples 16 kHz to 8040 Hz on both sides; its binary pattern codes could in principle flip on
  // a bit within the resamplers' difference of 0.5, which would show as a whole pattern's jump: none does here.
  for (const [label, tolerance, wav, model] of [
    ['default preset, 16 kHz mono 16-bit', 2e-4, GRID_WAV, MODEL],
    ['default preset, 44.1 kHz stereo 24-bit', 0.1, GRID_44K_WAV, MODEL],
    ['paper preset, 16 kHz → 8040 Hz', 1e-3, GRID_WAV, PAPER_MODEL],
    // Every shipped, trained model (the reference's cases in public/models/, found there by make-test-fixtures.py):
    // FAPs up to ~2600 units, so float32 rounding reaches ~5e-4.
    ...SHIPPED_CASES.map(
      (track) => [`shipped ${basename(track.model, '.json')} model`, 2e-3, GRID_WAV, join(root, track.model)] as const,
    ),
  ] as const) {
    it(`gives the Python reference runtime's FAPs on a GRID clip (${label})`, async () => {
      const io = capture();
      expect(await runCli(['analyze', wav, '--model', model], io)).toBe(0);
      const { header, rows } = parseCsv(io.out);
      const reference = referenceTrack(model, wav);
      expect(header).toEqual(['time', ...reference.faps.map((fap) => `fap${fap}`)]);
      expect(rows.length).toBe(reference.times.length);
      // The CLI prints frames clamped to FAP_LIMITS; Python's tracks are the network's, before any clamp (the
      // random-weight models go far past the limits): compared clamped alike. The clamp moves no value further
      // from its partner, so the tolerance holds as before.
      let worst = 0;
      let clamped = 0;
      rows.forEach(([time, ...values], n) => {
        expect(time).toBeCloseTo(reference.times[n]!, 6);
        const expected = createFapValues();
        reference.faps.forEach((fap, k) => (expected[fap] = reference.values[n]![k]!));
        clampToFapLimits(expected);
        values.forEach((value, k) => {
          const fap = reference.faps[k]!;
          if (expected[fap] !== Math.fround(reference.values[n]![k]!)) clamped += 1;
          worst = Math.max(worst, Math.abs(value - expected[fap]!));
        });
      });
      console.log(`${label}: ${clamped} of ${rows.length * reference.faps.length} reference values clamped`);
      expect(worst).toBeLessThan(tolerance);
    });
  }

  it('writes JSON with the FAP numbers and frames', async () => {
    const io = capture();
    expect(await runCli(['analyze', GRID_WAV, `--model=${MODEL}`, '--format', 'json'], io)).toBe(0);
    const json = JSON.parse(io.out) as { faps: number[]; frameRateHz: number; frames: { values: number[] }[] };
    expect(json.faps.length).toBeGreaterThan(0);
    expect(json.frameRateHz).toBe(25);
    expect(json.frames.length).toBe(75); // 3 s at 25 frames/s
    expect(
      json.frames.every((frame) => frame.values.length === json.faps.length && frame.values.every(Number.isFinite)),
    ).toBe(true);
  });

  it('reports a missing input on stderr with exit code 1', async () => {
    const io = capture();
    expect(await runCli(['analyze', join(folder, 'nope.wav'), '--model', MODEL], io)).toBe(1);
    expect(io.err).toMatch(/UNSUPPORTED_INPUT: the input .*nope\.wav does not exist/);
    expect(io.out).toBe('');
  });

  it("loads the playback kind's shipped model from the models folder when no model is given", async () => {
    // A models folder whose playback default is the fixture model: its CSV is the one --model gives.
    const models = mkdtempSync(join(tmpdir(), 'speechface-models-'));
    const sidecar = JSON.parse(readFileSync(MODEL, 'utf8')) as Record<
      'sequence' | 'streaming',
      { modelFile: string }
    > & {
      modelFile: string;
    };
    writeFileSync(join(models, `${DEFAULT_MODEL_NAMES.playback}.json`), JSON.stringify(sidecar));
    for (const file of [sidecar.modelFile, sidecar.sequence.modelFile, sidecar.streaming.modelFile])
      copyFileSync(join(dirname(MODEL), file), join(models, file));
    const folderIo = captureIo(join(folder, 'unused.json'), { defaultModel: undefined, modelsFolder: models });
    expect(await runCli(['analyze', GRID_WAV], folderIo)).toBe(0);
    const given = capture();
    expect(await runCli(['analyze', GRID_WAV, '--model', MODEL], given)).toBe(0);
    expect(folderIo.out).toBe(given.out);
  });

  it('reports a missing default model with MODEL_LOAD_FAILED', async () => {
    const io = capture();
    expect(await runCli(['analyze', GRID_WAV], io)).toBe(1);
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
