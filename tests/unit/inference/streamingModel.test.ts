// The streaming model (docs/contract.md, "Streaming model") in the TypeScript runtime: on the Python reference's
// golden vectors (tests/fixtures/golden/model-default-*.json, the `random-default` fixture model) its calls carrying
// state give the batch model's stored outputs, a stream pushed 10 ms at a time through it gives the stored FAP frames,
// and the shipped live model streamed gives its batch model's frames; by URL, loadModel fetches it first.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, describe, expect, it, vi } from 'vitest';
import { analyzeRawAudio, createFapStream } from '../../../src/inference/analyzeAudio.ts';
import { loadModel, type LoadedModel, type ModelLoadingSeams } from '../../../src/inference/loadModel.ts';
import { decodeWav } from '../../../src/audio/wavFile.ts';
import { startStubServer } from './helpers/stubServer.ts';
import { decodeArray, type StoredArray } from './helpers/goldenArrays.ts';
import { fapMatrix, goldenFapExcess, runOfFrames, streamInChunks, worstScaledDifference } from './helpers/modelRuns.ts';

vi.setConfig({ testTimeout: 60_000 });

const ROOT = new URL('../../../', import.meta.url).pathname;
const GOLDEN = join(ROOT, 'tests/fixtures/golden');
const MODELS = join(ROOT, 'tests/fixtures/models');
/** Streaming vs batch model: |Δ| ≤ 3e-5·(1 + rms_k) per output k (training/speechface_training/streaming_export.py). */
const STREAMING_TOLERANCE = 3e-5;

interface Sidecar {
  modelFile: string;
  streaming: { modelFile: string; framesPerOutput: number; stateShape: [number, number] };
  input: { shape: [string, number, number] };
}

function readSidecar(folder: string, name: string): Sidecar {
  return JSON.parse(readFileSync(join(folder, `${name}.json`), 'utf8')) as Sidecar;
}

const sidecar = readSidecar(MODELS, 'random-default');
const [, WINDOW_FRAMES, DIMENSION] = sidecar.input.shape;
const STEP = sidecar.streaming.framesPerOutput;
const SHAPE = { windowFrames: WINDOW_FRAMES, dimension: DIMENSION, step: STEP };

function modelFromBytes(folder: string, name: string, options: ModelLoadingSeams = {}): Promise<LoadedModel> {
  const files = readSidecar(folder, name);
  return loadModel(
    {
      sidecar: files,
      onnx: readFileSync(join(folder, files.modelFile)),
      streamingOnnx: readFileSync(join(folder, files.streaming.modelFile)),
      label: `${name}.json`,
    },
    options,
  );
}
const streamingModel = modelFromBytes(MODELS, 'random-default');
afterAll(async () => (await streamingModel).dispose());

const goldenFiles = readdirSync(GOLDEN).filter((name) => /^model-default-.*\.json$/.test(name));

describe('the streaming model on the golden vectors', () => {
  it('is loaded from the fixture sidecar', async () => {
    expect(goldenFiles.length).toBeGreaterThan(0);
    expect((await streamingModel).sequenceFramesPerOutput).toBe(STEP);
  });

  for (const name of goldenFiles) {
    const golden = JSON.parse(readFileSync(join(GOLDEN, name), 'utf8')) as {
      featureGolden: string;
      outputFrameCount: number;
      windows: StoredArray;
      outputs: StoredArray;
      faps: StoredArray;
      fapIds: number[];
      tolerance: { windowsAndFapsFromSamples: { relative: number; absolute: number } };
    };

    it(`${name}: a priming call, then calls of 1 and 3 windows carrying the state, give the batch outputs`, async () => {
      const model = await streamingModel;
      const frames = runOfFrames(decodeArray(golden.windows), golden.outputFrameCount, SHAPE);
      const { outputDimension } = model.decoder;
      const carry = { state: undefined as unknown };
      const outputs = new Float32Array(golden.outputFrameCount * outputDimension);
      // Each call gets the whole run of its windows, as FapStream passes a segment; carrying, only the new frames count.
      for (let first = 0, calls = 0; first < golden.outputFrameCount; calls += 1) {
        const count = Math.min(calls % 2 === 0 ? 1 : 3, golden.outputFrameCount - first);
        const run = frames.subarray(
          first * STEP * DIMENSION,
          (first * STEP + WINDOW_FRAMES + STEP * (count - 1)) * DIMENSION,
        );
        outputs.set(await model.runSequence!(run, run.length / DIMENSION, carry), first * outputDimension);
        first += count;
      }
      const worst = worstScaledDifference(outputs, decodeArray(golden.outputs), outputDimension);
      console.log(`${name}: max |streaming − batch| / (1 + rms) = ${worst.toExponential(2)}`);
      expect(worst).toBeLessThanOrEqual(STREAMING_TOLERANCE);
    });

    it(`${name}: the stream through the streaming model, pushed 10 ms at a time, gives the stored FAP frames`, async () => {
      const model = await streamingModel;
      const features = JSON.parse(readFileSync(join(GOLDEN, golden.featureGolden), 'utf8')) as {
        samples: StoredArray;
      };
      const samples = decodeArray(features.samples);
      const frames = await streamInChunks(createFapStream(model), samples, 160);
      expect(frames.length).toBe(golden.outputFrameCount);
      expect(goldenFapExcess(frames, golden)).toBeLessThanOrEqual(0);
    });
  }

  it('a state that does not continue (carry cleared) is not used: the call computes its whole run', async () => {
    const model = await streamingModel;
    const golden = JSON.parse(readFileSync(join(GOLDEN, goldenFiles[0]!), 'utf8')) as { windows: StoredArray };
    const frames = runOfFrames(decodeArray(golden.windows), 2, SHAPE);
    const window = frames.subarray(STEP * DIMENSION, (STEP + WINDOW_FRAMES) * DIMENSION); // the second window
    const fresh = await model.runSequence!(window, WINDOW_FRAMES);
    const carry = { state: undefined as unknown };
    await model.runSequence!(frames.subarray(0, WINDOW_FRAMES * DIMENSION), WINDOW_FRAMES, carry);
    expect(carry.state).toBeDefined();
    const carried = await model.runSequence!(window, WINDOW_FRAMES, carry);
    expect(worstScaledDifference(carried, fresh, model.decoder.outputDimension)).toBeLessThanOrEqual(
      STREAMING_TOLERANCE,
    );
  });
});

describe('a streaming model file that is another network', () => {
  it('is refused at load with MODEL_INCOMPATIBLE naming the inputs it lacks', async () => {
    const batchBytes = readFileSync(join(MODELS, sidecar.modelFile));
    const loading = loadModel({ sidecar, onnx: batchBytes, streamingOnnx: batchBytes, label: 'swapped.json' });
    await expect(loading).rejects.toThrow(
      /MODEL_INCOMPATIBLE: .*the sidecar's streaming model has \["features","state"\]/,
    );
  });
});

describe('the shipped live model streamed', () => {
  it('gives its batch model frames on 3 s of GRID speech pushed 10 ms at a time', async () => {
    const folder = join(ROOT, 'public/models');
    const streaming = await modelFromBytes(folder, 'live');
    const batch = await modelFromBytes(folder, 'live', { batchModelOnly: true });
    try {
      const { samples, sampleRateHz } = decodeWav(readFileSync(join(ROOT, 'tests/fixtures/audio/grid-s1-bbaf3s.wav')));
      // Count the calls that carry a state on: the stream's segments continue one another after the first.
      let continuing = 0;
      const runSequence = streaming.runSequence!.bind(streaming);
      const counted: LoadedModel = {
        ...streaming,
        runSequence: (frames, frameCount, carry) => {
          if (carry?.state !== undefined) continuing += 1;
          return runSequence(frames, frameCount, carry);
        },
      };
      const stream = createFapStream(counted);
      const chunk = Math.round(sampleRateHz / 100);
      const streamed = await streamInChunks(stream, samples, chunk);
      const fapIds = batch.sidecar.output.faps;
      const expected = fapMatrix(await analyzeRawAudio(batch, samples, sampleRateHz), fapIds);
      expect(streamed.length * fapIds.length).toBe(expected.length);
      expect(continuing).toBeGreaterThanOrEqual(streamed.length - 3); // all but the first (and the flush's)
      const worst = worstScaledDifference(fapMatrix(streamed, fapIds), expected, fapIds.length);
      console.log(`shipped live model: max |streamed − batch| / (1 + rms) = ${worst.toExponential(2)}`);
      expect(worst).toBeLessThanOrEqual(STREAMING_TOLERANCE);
    } finally {
      await streaming.dispose();
      await batch.dispose();
    }
  });
});

describe('loading a model with a streaming model by URL', () => {
  const files: Record<string, Buffer> = {
    '/m/random-default.json': readFileSync(join(MODELS, 'random-default.json')),
    '/m/random-default.onnx': readFileSync(join(MODELS, sidecar.modelFile)),
    '/m/random-default.streaming.onnx': readFileSync(join(MODELS, sidecar.streaming.modelFile)),
    '/renamed/stream-1234.onnx': readFileSync(join(MODELS, sidecar.streaming.modelFile)),
  };
  async function requestsOf(source: (url: string) => Parameters<typeof loadModel>[0]): Promise<string[]> {
    const server = await startStubServer((request, response) => {
      const body = files[request.url ?? ''];
      response.writeHead(body ? 200 : 404).end(body);
    });
    try {
      await (await loadModel(source(server.url))).dispose();
      return server.requests;
    } finally {
      await server.close();
    }
  }

  it('fetches the streaming model next to the sidecar, and nothing else', async () => {
    expect(await requestsOf((url) => `${url}m/random-default.json`)).toEqual([
      'GET /m/random-default.json',
      'GET /m/random-default.streaming.onnx',
    ]);
  });

  it('fetches it from streamingOnnxUrl when given', async () => {
    const source = (url: string) => ({
      sidecarUrl: `${url}m/random-default.json`,
      onnxUrl: `${url}m/random-default.onnx`,
      streamingOnnxUrl: `${url}renamed/stream-1234.onnx`,
    });
    expect(await requestsOf(source)).toEqual(['GET /m/random-default.json', 'GET /renamed/stream-1234.onnx']);
  });
});
