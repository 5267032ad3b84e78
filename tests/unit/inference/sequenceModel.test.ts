// The sequence model (docs/contract.md, "Sequence model") in the TypeScript runtime: on the Python reference's golden
// vectors (tests/fixtures/golden/model-default-*.json, the `random-default` fixture model) onnxruntime-web's sequence
// model gives the stored outputs, and the streaming path through it gives the stored FAP frames; by URL, loadModel
// fetches the sequence model instead of the batch one.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, describe, expect, it, vi } from 'vitest';
import { analyzeRawAudio, createFapStream } from '../../../src/inference/analyzeAudio.ts';
import {
  loadModel,
  type LoadedModel,
  type ModelLoadingSeams,
  type ModelSource,
} from '../../../src/inference/loadModel.ts';
import { startStubServer } from './helpers/stubServer.ts';
import { decodeArray, type StoredArray } from './helpers/goldenArrays.ts';
import { fapMatrix, goldenFapExcess, runOfFrames, streamInChunks, worstScaledDifference } from './helpers/modelRuns.ts';

vi.setConfig({ testTimeout: 60_000 });

const ROOT = new URL('../../../', import.meta.url).pathname;
const GOLDEN = join(ROOT, 'tests/fixtures/golden');
const MODELS = join(ROOT, 'tests/fixtures/models');
/** Sequence vs batch model: |Δ| ≤ 3e-5·(1 + rms_k) per output k (training/speechface_training/sequence_export.py). */
const SEQUENCE_TOLERANCE = 3e-5;

interface ModelGolden {
  featureGolden: string;
  outputFrameCount: number;
  windows: StoredArray;
  outputs: StoredArray;
  faps: StoredArray;
  fapIds: number[];
  tolerance: { windowsAndFapsFromSamples: { relative: number; absolute: number } };
}

const sidecar = JSON.parse(readFileSync(join(MODELS, 'random-default.json'), 'utf8')) as {
  modelFile: string;
  sequence: { modelFile: string; framesPerOutput: number };
  input: { shape: [string, number, number] };
};
const [, WINDOW_FRAMES, DIMENSION] = sidecar.input.shape;
const STEP = sidecar.sequence.framesPerOutput;
const SHAPE = { windowFrames: WINDOW_FRAMES, dimension: DIMENSION, step: STEP };

function fixtureModel(sequence: boolean): Promise<LoadedModel> {
  return loadModel({
    sidecar,
    onnx: readFileSync(join(MODELS, sidecar.modelFile)),
    ...(sequence ? { sequenceOnnx: readFileSync(join(MODELS, sidecar.sequence.modelFile)) } : {}),
    label: 'random-default.json',
  });
}
const sequenceModel = fixtureModel(true);
const batchModel = fixtureModel(false);
afterAll(async () => {
  await (await sequenceModel).dispose();
  await (await batchModel).dispose();
});

const goldenFiles = readdirSync(GOLDEN).filter((name) => /^model-default-.*\.json$/.test(name));

describe('the sequence model on the golden vectors', () => {
  it('is loaded from the fixture sidecar', async () => {
    expect(goldenFiles.length).toBeGreaterThan(0);
    expect((await sequenceModel).sequenceFramesPerOutput).toBe(STEP);
    expect((await batchModel).sequenceFramesPerOutput).toBeUndefined();
  });

  for (const name of goldenFiles) {
    const golden = JSON.parse(readFileSync(join(GOLDEN, name), 'utf8')) as ModelGolden;

    it(`${name}: one call on the run of stored windows gives Python onnxruntime's batch outputs`, async () => {
      const model = await sequenceModel;
      const frames = runOfFrames(decodeArray(golden.windows), golden.outputFrameCount, SHAPE);
      const outputs = await model.runSequence!(frames, frames.length / DIMENSION);
      const worst = worstScaledDifference(outputs, decodeArray(golden.outputs), model.decoder.outputDimension);
      console.log(`${name}: max |sequence − batch| / (1 + rms) = ${worst.toExponential(2)}`);
      expect(worst).toBeLessThanOrEqual(SEQUENCE_TOLERANCE);
    });

    it(`${name}: the stream through the sequence model, pushed 10 ms at a time, gives the stored FAP frames`, async () => {
      const model = await sequenceModel;
      const features = JSON.parse(readFileSync(join(GOLDEN, golden.featureGolden), 'utf8')) as {
        samples: StoredArray;
        sampleRateHz: number;
      };
      const samples = decodeArray(features.samples);
      expect(features.sampleRateHz).toBe(model.timing.sampleRateHz);
      const frames = await streamInChunks(createFapStream(model), samples, 160);
      expect(frames.length).toBe(golden.outputFrameCount);
      expect(goldenFapExcess(frames, golden)).toBeLessThanOrEqual(0);
    });
  }

  it('gives the batch model frames on a whole signal (analyzeRawAudio)', async () => {
    const features = JSON.parse(readFileSync(join(GOLDEN, 'features-default-speech.json'), 'utf8')) as {
      samples: StoredArray;
      sampleRateHz: number;
    };
    const samples = decodeArray(features.samples);
    const fapIds = (await batchModel).sidecar.output.faps;
    const batch = fapMatrix(await analyzeRawAudio(await batchModel, samples, features.sampleRateHz), fapIds);
    const sequence = fapMatrix(await analyzeRawAudio(await sequenceModel, samples, features.sampleRateHz), fapIds);
    expect(worstScaledDifference(sequence, batch, fapIds.length)).toBeLessThanOrEqual(SEQUENCE_TOLERANCE);
  });
});

describe('loading a model with a sequence model by URL', () => {
  const files: Record<string, Buffer> = {
    '/m/random-default.json': readFileSync(join(MODELS, 'random-default.json')),
    '/m/random-default.onnx': readFileSync(join(MODELS, sidecar.modelFile)),
    '/m/random-default.sequence.onnx': readFileSync(join(MODELS, sidecar.sequence.modelFile)),
    '/renamed/seq-1234.onnx': readFileSync(join(MODELS, sidecar.sequence.modelFile)),
  };
  /** Loads `source(server URL)` from a stub server of the fixture files; its framesPerOutput and the requests. */
  async function loadServed(
    source: (url: string) => ModelSource,
    options: ModelLoadingSeams = {},
  ): Promise<[number | undefined, string[]]> {
    const server = await startStubServer((request, response) => {
      const body = files[request.url ?? ''];
      response.writeHead(body ? 200 : 404).end(body);
    });
    try {
      const model = await loadModel(source(server.url), options);
      await model.dispose();
      return [model.sequenceFramesPerOutput, server.requests];
    } finally {
      await server.close();
    }
  }

  it('fetches the sequence model next to the sidecar, not the batch model (streaming model declined)', async () => {
    expect(await loadServed((url) => `${url}m/random-default.json`, { noStreamingModel: true })).toEqual([
      STEP,
      ['GET /m/random-default.json', 'GET /m/random-default.sequence.onnx'],
    ]);
  });

  it('fetches the sequence model from sequenceOnnxUrl when given', async () => {
    const source = (url: string) => ({
      sidecarUrl: `${url}m/random-default.json`,
      onnxUrl: `${url}m/random-default.onnx`,
      sequenceOnnxUrl: `${url}renamed/seq-1234.onnx`,
    });
    expect(await loadServed(source)).toEqual([STEP, ['GET /m/random-default.json', 'GET /renamed/seq-1234.onnx']]);
  });

  it('uses the batch model alone when only onnxUrl is given', async () => {
    const source = (url: string) => ({
      sidecarUrl: `${url}m/random-default.json`,
      onnxUrl: `${url}m/random-default.onnx`,
    });
    expect(await loadServed(source)).toEqual([undefined, ['GET /m/random-default.json', 'GET /m/random-default.onnx']]);
  });
});
