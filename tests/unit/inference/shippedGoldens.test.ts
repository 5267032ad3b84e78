// Parity of every shipped model (each sidecar in public/models, found in the folder) with the Python reference runtime
// on its golden vectors (tests/fixtures/golden/shipped-<model>-<signal>.json, written by `speechface_training golden`):
// the TypeScript pipeline from the stored samples, loaded as the runtime loads it (with its sequence model where the
// sidecar names one), gives the stored FAP frames, analysed whole and streamed 10 ms at a time.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, describe, expect, it, vi } from 'vitest';
import { analyzeRawAudio, createFapStream } from '../../../src/inference/analyzeAudio.ts';
import type { ModelFrame } from '../../../src/inference/fapStream.ts';
import { decodeArray, type StoredArray } from './helpers/goldenArrays.ts';
import { ModelFiles } from './helpers/modelFiles.ts';
import { streamInChunks } from './helpers/modelRuns.ts';

vi.setConfig({ testTimeout: 60_000 });

const ROOT = new URL('../../../', import.meta.url).pathname;
const GOLDEN = join(ROOT, 'tests/fixtures/golden');
const SHIPPED = join(ROOT, 'public/models');

interface ShippedGolden {
  modelPath: string;
  featureGolden: string;
  signal: string;
  outputFrameCount: number;
  times: StoredArray;
  faps: StoredArray;
  fapIds: number[];
  tolerance: { windowsAndFapsFromSamples: { relative: number; absolute: number } };
}

const readJson = (path: string): unknown => JSON.parse(readFileSync(path, 'utf8'));
const shippedSidecars = readdirSync(SHIPPED)
  .filter((name) => name.endsWith('.json'))
  .filter((name) => (readJson(join(SHIPPED, name)) as { format?: string }).format === 'speechface-model');
const goldenFiles = readdirSync(GOLDEN).filter((name) => /^shipped-.*\.json$/.test(name));

/** The shipped models, with their sequence models as the runtime loads them. */
const models = new ModelFiles(true);
afterAll(() => models.dispose());

/**
 * The largest |actual − stored| beyond the golden's tolerance (≤ 0: within it) over `[frames, fapIds]`; logs the
 * largest |actual − stored| itself, FAP units.
 */
function worstExcess(frames: ModelFrame[], golden: ShippedGolden, label: string): number {
  const expected = decodeArray(golden.faps);
  const { relative, absolute } = golden.tolerance.windowsAndFapsFromSamples;
  let worst = -Infinity;
  let largest = 0;
  frames.forEach((frame, n) =>
    golden.fapIds.forEach((fap, k) => {
      const value = expected[n * golden.fapIds.length + k]!;
      const difference = Math.abs(frame.values[fap]! - value);
      largest = Math.max(largest, difference);
      worst = Math.max(worst, difference - (relative * Math.abs(value) + absolute));
    }),
  );
  console.log(`${label}: max |ts − python| = ${largest.toExponential(2)} FAP units`);
  return worst;
}

function storedSamples(golden: ShippedGolden): { samples: Float32Array; sampleRateHz: number } {
  const features = readJson(join(GOLDEN, golden.featureGolden)) as { samples: StoredArray; sampleRateHz: number };
  return { samples: decodeArray(features.samples), sampleRateHz: features.sampleRateHz };
}

describe('the shipped models against the Python reference runtime', () => {
  it('have goldens for every sidecar in public/models, and none for a model that does not ship', () => {
    expect(shippedSidecars).toEqual(expect.arrayContaining(['default.json', 'paper.json']));
    const covered = new Set(goldenFiles.map((name) => (readJson(join(GOLDEN, name)) as ShippedGolden).modelPath));
    expect([...covered].sort()).toEqual(shippedSidecars.map((name) => `public/models/${name}`).sort());
  });

  for (const name of goldenFiles) {
    const golden = readJson(join(GOLDEN, name)) as ShippedGolden;

    it(`${name}: samples → features → model → decode → smoothing gives the stored FAP frames`, async () => {
      const model = await models.get(join(ROOT, golden.modelPath), golden.modelPath);
      const { samples, sampleRateHz } = storedSamples(golden);
      const frames = await analyzeRawAudio(model, samples, sampleRateHz);
      expect(frames.length).toBe(golden.outputFrameCount);
      const times = decodeArray(golden.times);
      frames.forEach((frame, n) => expect(frame.time).toBeCloseTo(times[n]!, 6));
      expect(worstExcess(frames, golden, `${name}, whole`)).toBeLessThanOrEqual(0);
    });

    it(`${name}: the stream, pushed 10 ms at a time, gives the stored FAP frames`, async () => {
      const model = await models.get(join(ROOT, golden.modelPath), golden.modelPath);
      const { samples, sampleRateHz } = storedSamples(golden);
      const frames = await streamInChunks(createFapStream(model), samples, Math.round(sampleRateHz / 100));
      expect(frames.length).toBe(golden.outputFrameCount);
      expect(worstExcess(frames, golden, `${name}, streamed`)).toBeLessThanOrEqual(0);
    });
  }
});
