// onnxruntime-web configuration: wasm only, single-threaded unless the page is cross-origin isolated (threads
// need SharedArrayBuffer), wasm files from where the caller says or, by default, next to onnxruntime-web's own
// module as the page's bundler serves it (the page's origin, never a CDN).
import * as ort from 'onnxruntime-web/wasm';

export interface OnnxRuntimeOptions {
  /**
   * Where `ort-wasm-simd-threaded.{mjs,wasm}` are served: a folder URL ending in '/', or one URL per file as
   * onnxruntime-web's `env.wasm.wasmPaths` takes it. Default: left to onnxruntime-web, which resolves them next
   * to its module (your bundler copies them to your origin).
   */
  wasmPaths?: string | { wasm?: string; mjs?: string };
  /** Worker threads for inference; default 1, or up to 4 where `crossOriginIsolated` allows threads. */
  numThreads?: number;
}

/** The thread count used when none is given: threads only where SharedArrayBuffer is available. */
export function defaultThreadCount(): number {
  const isolated = (globalThis as { crossOriginIsolated?: boolean }).crossOriginIsolated === true;
  if (!isolated) return 1;
  const cores = (globalThis.navigator as Navigator | undefined)?.hardwareConcurrency ?? 1;
  return Math.max(1, Math.min(4, cores));
}

let configured = false;

/**
 * Applies the options to onnxruntime-web's global `env` (it has one per page); call before the first session.
 * Later calls with other options take effect for sessions created after them.
 */
export function configureOnnxRuntime(options: OnnxRuntimeOptions = {}): typeof ort {
  if (options.wasmPaths !== undefined) {
    ort.env.wasm.wasmPaths =
      typeof options.wasmPaths === 'string'
        ? options.wasmPaths
        : {
            ...(options.wasmPaths.wasm ? { wasm: options.wasmPaths.wasm } : {}),
            ...(options.wasmPaths.mjs ? { mjs: options.wasmPaths.mjs } : {}),
          };
  }
  if (options.numThreads !== undefined || !configured)
    ort.env.wasm.numThreads = options.numThreads ?? defaultThreadCount();
  ort.env.logLevel = 'error';
  configured = true;
  return ort;
}

export { ort };
