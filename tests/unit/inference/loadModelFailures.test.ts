// A model or runtime file that cannot be fetched fails loadModel with MODEL_LOAD_FAILED naming the URL and the fix,
// never a promise that stays pending. Served from a local server on 127.0.0.1. No wall-clock bound: a refused file
// fails with no timeout configured (timeoutSeconds: Infinity), so only the refusal can end it; a stalled one fails
// with a small configured timeout, and the message says it was that timeout. A hang fails the test by its timeout.
// This file has its own onnxruntime-web instance (vitest isolates test files); the last test leaves it failed on
// purpose.
import { pathToFileURL } from 'node:url';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { loadModel } from '../../../src/inference/loadModel.ts';
import { ort } from '../../../src/inference/onnxRuntime.ts';
import { startStubServer, type StubServer } from './helpers/stubServer.ts';
import { tinyModel } from './helpers/tinyModels.ts';

// Generous: onnxruntime-web's wasm start-up takes seconds on a loaded machine; a hang still fails.
vi.setConfig({ testTimeout: 60_000 });

/** The error `promise` rejects with; fails if it resolves. */
function rejection(promise: Promise<unknown>): Promise<unknown> {
  return promise.then(
    () => {
      throw new Error('loadModel resolved; expected an error');
    },
    (error: unknown) => error,
  );
}

const originalWasmPaths = ort.env.wasm.wasmPaths;
let server: StubServer | undefined;

afterEach(async () => {
  ort.env.wasm.wasmPaths = originalWasmPaths;
  await server?.close();
  server = undefined;
});

describe('loadModel when onnxruntime-web runtime files cannot be fetched', () => {
  it('fails with MODEL_LOAD_FAILED naming the missing .mjs and the fix when the wasmPaths folder answers 404', async () => {
    server = await startStubServer((_, response) => response.writeHead(404).end('not found'));
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const error = await rejection(
      loadModel(
        { sidecar, onnx },
        { skipFeatureCheck: true, wasmPaths: `${server.url}ort/`, timeoutSeconds: Infinity },
      ),
    );
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain(`${server.url}ort/ort-wasm-simd-threaded.mjs gave HTTP 404`);
    expect(String(error)).toMatch(/serve onnxruntime-web's .*from your origin.*`wasmPaths` option/);
  });

  it('fails with MODEL_LOAD_FAILED naming the .wasm URL when it answers 403', async () => {
    server = await startStubServer((_, response) => response.writeHead(403).end('forbidden'));
    const wasm = `${server.url}assets/ort-wasm-simd-threaded.wasm`;
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const error = await rejection(
      loadModel({ sidecar, onnx }, { skipFeatureCheck: true, wasmPaths: { wasm }, timeoutSeconds: Infinity }),
    );
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain(`${wasm} gave HTTP 403`);
    expect(String(error)).toContain('`wasmPaths` option');
  });

  it('fails within timeoutSeconds, naming the .wasm URL, when its server never answers', async () => {
    server = await startStubServer(() => undefined); // accepts the connection, never answers
    const wasm = `${server.url}ort-wasm-simd-threaded.wasm`;
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const error = await rejection(
      loadModel({ sidecar, onnx }, { skipFeatureCheck: true, wasmPaths: { wasm }, timeoutSeconds: 0.5 }),
    );
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain(`${wasm} did not answer within 0.5 s`);
    expect(server.requests.some((request) => request.endsWith('/ort-wasm-simd-threaded.wasm'))).toBe(true);
  });
});

describe('loadModel when the model files cannot be fetched', () => {
  it('fails within timeoutSeconds, naming the sidecar URL, when its server never answers', async () => {
    server = await startStubServer(() => undefined);
    const sidecarUrl = `${server.url}models/tiny.json`;
    const error = await rejection(loadModel(sidecarUrl, { timeoutSeconds: 0.5 }));
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain(`the sidecar ${sidecarUrl} did not finish within 0.5 s`);
    expect(server.requests).toEqual(['GET /models/tiny.json']);
  });

  it('fails within timeoutSeconds, naming the ONNX URL, when its body never finishes', async () => {
    const { sidecar } = tinyModel('tiny-direct');
    server = await startStubServer((request, response) => {
      if (request.url?.endsWith('.json')) response.writeHead(200).end(JSON.stringify(sidecar));
      else response.writeHead(200, { 'content-length': '1000' }).write('\u0008'); // headers and 1 of 1000 bytes
    });
    const error = await rejection(
      loadModel(`${server.url}models/tiny-direct.json`, { skipFeatureCheck: true, timeoutSeconds: 0.5 }),
    );
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain(`the ONNX model ${server.url}models/tiny-direct.onnx did not finish within 0.5 s`);
    expect(server.requests).toEqual(['GET /models/tiny-direct.json', 'GET /models/tiny-direct.onnx']);
  });

  it('refuses a timeout that is not a positive number of seconds', async () => {
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const error = await rejection(loadModel({ sidecar, onnx }, { timeoutSeconds: 0 }));
    expect(isSpeechFaceError(error, 'INVALID_OPTIONS')).toBe(true);
  });
});

describe('loadModel when onnxruntime-web itself fails to load its runtime (no probe: a file: URL)', () => {
  // Last: onnxruntime-web stays failed for this file's module instance afterwards.
  it('fails with MODEL_LOAD_FAILED naming the .wasm URL and the fix', async () => {
    const wasm = pathToFileURL('/nonexistent/speechface/ort-wasm-simd-threaded.wasm').href;
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const error = await rejection(
      loadModel({ sidecar, onnx }, { skipFeatureCheck: true, wasmPaths: { wasm }, timeoutSeconds: Infinity }),
    );
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain(`could not load its wasm runtime from ${wasm}`);
    expect(String(error)).toContain('`wasmPaths` option');
  });
});
