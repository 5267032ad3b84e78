import { describe, expect, it, vi } from 'vitest';
import { loadModel } from '../../../src/inference/loadModel.ts';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { tinyModel } from './helpers/tinyModels.ts';

// The first test exports the tiny models with Python (a few seconds).
vi.setConfig({ testTimeout: 30_000 });

describe('loading and running a model with onnxruntime-web', () => {
  it('gives what Python onnxruntime gives on the same windows (1e-5 absolute)', async () => {
    for (const name of ['tiny-direct', 'tiny-pattern'] as const) {
      const { sidecar, onnx, io } = tinyModel(name);
      const model = await loadModel({ sidecar, onnx, label: name }, { skipFeatureCheck: true });
      const outputs = await model.run(Float32Array.from(io.inputs), io.batch);
      expect(outputs.length).toBe(io.outputs.length);
      outputs.forEach((value, i) => expect(Math.abs(value - io.outputs[i]!)).toBeLessThan(1e-5));
      await model.dispose();
    }
  });

  it('fails with MODEL_LOAD_FAILED on bytes that are not ONNX', async () => {
    const { sidecar } = tinyModel('tiny-direct');
    const error = await loadModel({ sidecar, onnx: new Uint8Array([1, 2, 3, 4]) }, { skipFeatureCheck: true }).catch(
      (e: unknown) => e,
    );
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
  });

  it('fails with MODEL_INCOMPATIBLE when the sidecar names another input', async () => {
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const renamed = { ...sidecar, input: { name: 'audio', shape: ['batch', 6, 4] } };
    const error = await loadModel({ sidecar: renamed, onnx }, { skipFeatureCheck: true }).catch((e: unknown) => e);
    expect(isSpeechFaceError(error, 'MODEL_INCOMPATIBLE')).toBe(true);
    expect(String(error)).toMatch(/"audio"/);
  });

  it('fetches the ONNX file named by the sidecar next to its URL', async () => {
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const requested: string[] = [];
    const fakeFetch = (async (url: URL) => {
      requested.push(String(url));
      const body = String(url).endsWith('.json') ? JSON.stringify(sidecar) : new Blob([onnx.slice()]);
      return new Response(body);
    }) as typeof fetch;
    const model = await loadModel('https://example.test/models/tiny-direct.json', {
      fetch: fakeFetch,
      skipFeatureCheck: true,
    });
    expect(requested).toEqual([
      'https://example.test/models/tiny-direct.json',
      'https://example.test/models/tiny-direct.onnx',
    ]);
    await model.dispose();
  });

  it('fetches the ONNX file from onnxUrl when one is given with the sidecar URL', async () => {
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const requested: string[] = [];
    const fakeFetch = (async (url: URL) => {
      requested.push(String(url));
      const body = String(url).endsWith('.json') ? JSON.stringify(sidecar) : new Blob([onnx.slice()]);
      return new Response(body);
    }) as typeof fetch;
    const model = await loadModel(
      {
        sidecarUrl: 'https://example.test/assets/default-a1.json',
        onnxUrl: 'https://example.test/assets/default-b2.onnx',
      },
      { fetch: fakeFetch, skipFeatureCheck: true },
    );
    expect(requested).toEqual([
      'https://example.test/assets/default-a1.json',
      'https://example.test/assets/default-b2.onnx',
    ]);
    await model.dispose();
  });

  it('fails with MODEL_LOAD_FAILED saying so when the sidecar URL serves an HTML page', async () => {
    const fakeFetch = (async () => new Response('<!doctype html><html></html>')) as unknown as typeof fetch;
    await expect(loadModel('https://example.test/models/default.json', { fetch: fakeFetch })).rejects.toThrow(
      /MODEL_LOAD_FAILED: the sidecar https:\/\/example.test\/models\/default.json is not JSON \(it is HTML/,
    );
  });

  it('fails with MODEL_LOAD_FAILED naming the URL on HTTP 404', async () => {
    const fakeFetch = (async () => new Response('missing', { status: 404 })) as unknown as typeof fetch;
    await expect(loadModel('https://example.test/m.json', { fetch: fakeFetch })).rejects.toThrow(
      /MODEL_LOAD_FAILED: fetching the sidecar https:\/\/example.test\/m.json gave HTTP 404/,
    );
  });
});
