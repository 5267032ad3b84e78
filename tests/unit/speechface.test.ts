import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { SpeechFace } from '../../src/speechface.ts';
import { bufferSource, mediaStreamSource, pushSource } from '../../src/index.ts';
import { isSpeechFaceError } from '../../src/errors.ts';
import { DEFAULT_MODEL_NAMES } from '../../src/inference/modelChoice.ts';
import { startStubServer } from './inference/helpers/stubServer.ts';

async function rejection(promise: Promise<unknown>): Promise<unknown> {
  return promise.then(
    () => undefined,
    (error: unknown) => error,
  );
}

describe('SpeechFace options', () => {
  it('refuses an unknown option, naming it', async () => {
    const error = await rejection(SpeechFace.create({ modle: 'x.json' } as never));
    expect(isSpeechFaceError(error, 'INVALID_OPTIONS')).toBe(true);
    expect(String(error)).toMatch(/unknown option "modle"/);
  });

  it('refuses a thread count that is not a positive integer', async () => {
    const error = await rejection(SpeechFace.create({ model: 'm.json', numThreads: 0.5 }));
    expect(String(error)).toMatch(/INVALID_OPTIONS: options.numThreads must be an integer >= 1, got 0.5/);
  });

  it('refuses speech thresholds in the wrong order', async () => {
    const error = await rejection(SpeechFace.create({ model: 'm.json', speech: { startThresholdDb: -60 } }));
    expect(String(error)).toMatch(/endThresholdDb must be <= startThresholdDb/);
  });

  it('refuses a load timeout that is not seconds > 0', async () => {
    const error = await rejection(SpeechFace.create({ model: 'm.json', loadTimeoutSeconds: -1 }));
    expect(String(error)).toMatch(/INVALID_OPTIONS: options.loadTimeoutSeconds must be seconds > 0/);
  });

  it('refuses a liveCapture other than "auto" or "worklet", naming both', async () => {
    const error = await rejection(SpeechFace.create({ model: 'm.json', liveCapture: 'track' as never }));
    expect(String(error)).toMatch(/INVALID_OPTIONS: options.liveCapture must be "auto" or "worklet", got track/);
  });

  it("refuses an onnxRuntimeUrl that is not a URL, naming onnxruntime-web's module", async () => {
    const error = await rejection(SpeechFace.create({ model: 'm.json', onnxRuntimeUrl: 'http://[not a host' }));
    expect(String(error)).toMatch(/INVALID_OPTIONS: options.onnxRuntimeUrl must be a URL \(onnxruntime-web's ort.wasm/);
  });

  it("fails with MODEL_LOAD_FAILED naming the URL, never hangs, when onnxruntime-web's .wasm answers 404", async () => {
    const server = await startStubServer((_, response) => response.writeHead(404).end('not found'));
    try {
      const models = new URL('../../public/models/', import.meta.url);
      const model = {
        sidecar: readFileSync(new URL('default.json', models), 'utf8'),
        onnx: readFileSync(new URL('default.onnx', models)),
      };
      const wasm = `${server.url}ort/ort-wasm-simd-threaded.wasm`;
      // No load timeout: only the 404 itself can end it (a hang fails the test by its timeout).
      const error = await rejection(SpeechFace.create({ model, wasmPaths: { wasm }, loadTimeoutSeconds: Infinity }));
      expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
      expect(String(error)).toContain(`${wasm} gave HTTP 404`);
      expect(String(error)).toContain('`wasmPaths` option');
    } finally {
      await server.close();
    }
  }, 60_000); // generous: onnxruntime-web starts in seconds on a loaded machine

  it('defaults to the shipped models next to the library code (Node cannot fetch them: a clear MODEL_LOAD_FAILED)', async () => {
    const error = await rejection(SpeechFace.create());
    const names = [...new Set(Object.values(DEFAULT_MODEL_NAMES))].join('|');
    expect(String(error)).toMatch(
      new RegExp(`MODEL_LOAD_FAILED: fetching the sidecar file://.*/public/models/(${names})\\.json`),
    );
  });
});

describe('sources', () => {
  it('refuse a MediaStream without an audio track', () => {
    const stream = { getAudioTracks: () => [] } as unknown as MediaStream;
    expect(() => mediaStreamSource(stream)).toThrow(/UNSUPPORTED_INPUT: the MediaStream has no audio track/);
  });

  it('refuse an out-of-range start delay', () => {
    expect(() => bufferSource(new ArrayBuffer(8), { startDelaySeconds: -1 })).toThrow(/INVALID_OPTIONS/);
  });

  it('say a push source must be connected before use', () => {
    expect(() => pushSource().append(new Float32Array(10), 16000)).toThrow(
      /INVALID_STATE: the push source is not connected/,
    );
  });
});
