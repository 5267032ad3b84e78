// The hang itself: when the .wasm response never completes, onnxruntime-web's InferenceSession.create stays
// pending for ever (env.wasm.initTimeout defaults to 0, no bound). loadModel bounds it. Its own file, because the
// stuck initialisation leaves this module instance's onnxruntime-web unusable.
import { afterEach, describe, expect, it } from 'vitest';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { loadModel } from '../../../src/inference/loadModel.ts';
import { startStubServer, type StubServer } from './helpers/stubServer.ts';
import { tinyModel } from './helpers/tinyModels.ts';

let server: StubServer | undefined;

afterEach(async () => {
  await server?.close();
  server = undefined;
});

describe('loadModel when onnxruntime-web never finishes initialising', () => {
  it('fails with MODEL_LOAD_FAILED naming the .wasm URL after timeoutSeconds', async () => {
    // The probe (HEAD) is answered; the download (GET) sends its headers and then nothing.
    server = await startStubServer((request, response) => {
      if (request.method === 'HEAD') response.writeHead(200, { 'content-type': 'application/wasm' }).end();
      else response.writeHead(200, { 'content-type': 'application/wasm', 'content-length': '1000000' }).write('\0asm');
    });
    const wasm = `${server.url}ort-wasm-simd-threaded.wasm`;
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const error = await loadModel(
      { sidecar, onnx },
      { skipFeatureCheck: true, wasmPaths: { wasm }, timeoutSeconds: 1 },
    ).catch((e: unknown) => e);
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain(`onnxruntime-web did not initialise within 1 s (its runtime from ${wasm}`);
    expect(String(error)).toContain('`wasmPaths` option');
    expect(server.requests).toContain('GET /ort-wasm-simd-threaded.wasm');
  }, 60_000); // generous for a loaded machine; the message says the configured 1 s timeout ended it
});
