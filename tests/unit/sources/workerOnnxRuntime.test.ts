import { describe, expect, it } from 'vitest';
import * as ort from 'onnxruntime-web/wasm';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { importOnnxRuntime } from '../../../src/sources/workerOnnxRuntime.ts';

// A Worker without a bundler: its bare specifier does not resolve (import maps do not reach Workers).
const unresolvedBare = (): Promise<unknown> =>
  Promise.reject(new TypeError('Failed to resolve module specifier "onnxruntime-web/wasm"'));

describe("the analysis Worker's onnxruntime-web", () => {
  it('is the bundled import when it resolves, without fetching the URL the page resolved', async () => {
    const fetched: string[] = [];
    const module = await importOnnxRuntime(
      { resolvedUrl: 'http://localhost/node_modules/onnxruntime-web/dist/ort.wasm.bundle.min.mjs' },
      async (url) => fetched.push(url),
      async () => ort,
    );
    expect(module).toBe(ort);
    expect(fetched).toEqual([]);
  });

  it("is imported from the page's import map URL when the bare import does not resolve", async () => {
    const url = 'http://localhost/node_modules/onnxruntime-web/dist/ort.wasm.bundle.min.mjs';
    const fetched: string[] = [];
    const module = await importOnnxRuntime(
      { resolvedUrl: url },
      async (from) => (fetched.push(from), ort),
      unresolvedBare,
    );
    expect(module).toBe(ort);
    expect(fetched).toEqual([url]);
  });

  it('is imported from onnxRuntimeUrl alone when the caller gives it', async () => {
    const fetched: string[] = [];
    let bundledTried = false;
    await importOnnxRuntime(
      { url: 'http://localhost/ort/ort.mjs', resolvedUrl: 'http://localhost/other.mjs' },
      async (from) => (fetched.push(from), ort),
      async () => ((bundledTried = true), ort),
    );
    expect(fetched).toEqual(['http://localhost/ort/ort.mjs']);
    expect(bundledTried).toBe(false);
  });

  it('fails with MODEL_LOAD_FAILED naming what was tried and the onnxRuntimeUrl fix when nothing loads', async () => {
    const error = await importOnnxRuntime({}, async () => ort, unresolvedBare).catch((caught: unknown) => caught);
    expect(isSpeechFaceError(error) && error.code).toBe('MODEL_LOAD_FAILED');
    expect(String(error)).toMatch(/onnxruntime-web\/wasm.*Failed to resolve module specifier/);
    expect(String(error)).toContain('onnxRuntimeUrl');
  });

  it('rejects a URL whose module is not onnxruntime-web', async () => {
    const error = await importOnnxRuntime(
      { url: 'http://localhost/wrong.mjs' },
      async () => ({ default: 1 }),
      unresolvedBare,
    ).catch((caught: unknown) => caught);
    expect(isSpeechFaceError(error) && error.code).toBe('MODEL_LOAD_FAILED');
    expect(String(error)).toContain('http://localhost/wrong.mjs is not onnxruntime-web');
  });
});
