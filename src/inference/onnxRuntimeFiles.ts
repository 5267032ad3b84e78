// Where onnxruntime-web fetches its runtime (`ort-wasm-simd-threaded.mjs` and `.wasm`), and a probe of those URLs
// before it initialises: a missing file becomes a MODEL_LOAD_FAILED naming the URL and the fix, not onnxruntime's
// "no available backend found" (or, from a server that never answers, a `create()` that never settles).
import { SpeechFaceError } from '../errors.ts';
import { withTimeout } from './withTimeout.ts';

/** onnxruntime-web's wasm build (`onnxruntime-web/wasm`): the module and the binary it loads. */
export const ORT_RUNTIME_FILES = { mjs: 'ort-wasm-simd-threaded.mjs', wasm: 'ort-wasm-simd-threaded.wasm' } as const;

/** How to fix a runtime file that cannot be fetched; part of every such message. */
export const ORT_RUNTIME_FIX =
  "serve onnxruntime-web's dist/ort-wasm-simd-threaded.{mjs,wasm} from your origin (your bundler or a copy step), " +
  'or set the `wasmPaths` option to the folder URL that serves them';

/** The runtime files' URLs given by `env.wasm.wasmPaths`; empty when it is unset (onnxruntime-web's own default). */
export function ortRuntimeUrls(wasmPaths: unknown, baseUrl?: string): URL[] {
  const resolve = (url: unknown): URL | undefined => {
    const text = url instanceof URL ? url.href : typeof url === 'string' ? url : undefined;
    if (!text) return undefined;
    try {
      return new URL(text, baseUrl);
    } catch {
      return undefined;
    }
  };
  if (typeof wasmPaths === 'string')
    return [resolve(wasmPaths + ORT_RUNTIME_FILES.mjs), resolve(wasmPaths + ORT_RUNTIME_FILES.wasm)].filter(
      (url): url is URL => url !== undefined,
    );
  if (typeof wasmPaths === 'object' && wasmPaths !== null) {
    const paths = wasmPaths as { mjs?: unknown; wasm?: unknown };
    return [resolve(paths.mjs), resolve(paths.wasm)].filter((url): url is URL => url !== undefined);
  }
  return [];
}

/** A human description of where the runtime is fetched from, for error messages. */
export function describeOrtRuntimeLocation(wasmPaths: unknown, baseUrl?: string): string {
  const urls = ortRuntimeUrls(wasmPaths, baseUrl);
  if (urls.length > 0) return urls.map((url) => url.href).join(' and ');
  return `${ORT_RUNTIME_FILES.wasm} next to onnxruntime-web's module (the default; wasmPaths is unset)`;
}

/**
 * Checks with a HEAD request that each http(s) runtime URL answers 2xx; throws MODEL_LOAD_FAILED naming the first
 * that does not (HTTP status, network error, or no answer within `timeoutSeconds`). Other schemes (file:, blob:,
 * data:) are left to onnxruntime-web; a server that refuses HEAD (405, 501) is given the benefit of the doubt.
 */
export async function probeOrtRuntimeFiles(
  urls: readonly URL[],
  fetchFunction: typeof fetch,
  timeoutSeconds: number,
): Promise<void> {
  for (const url of urls) {
    if (url.protocol !== 'http:' && url.protocol !== 'https:') continue;
    const controller = new AbortController();
    let response: Response;
    try {
      response = await withTimeout(
        fetchFunction(url, { method: 'HEAD', signal: controller.signal }),
        timeoutSeconds,
        () => {
          controller.abort();
          return new SpeechFaceError(
            'MODEL_LOAD_FAILED',
            `onnxruntime-web's runtime file ${url.href} did not answer within ${timeoutSeconds} s; ${ORT_RUNTIME_FIX}`,
          );
        },
      );
    } catch (error) {
      if (error instanceof SpeechFaceError) throw error;
      throw new SpeechFaceError(
        'MODEL_LOAD_FAILED',
        `fetching onnxruntime-web's runtime file ${url.href} failed (${String(error)}); ${ORT_RUNTIME_FIX}`,
        { cause: error },
      );
    }
    if (response.ok || response.status === 405 || response.status === 501) continue;
    throw new SpeechFaceError(
      'MODEL_LOAD_FAILED',
      `fetching onnxruntime-web's runtime file ${url.href} gave HTTP ${response.status}; ${ORT_RUNTIME_FIX}`,
    );
  }
}
