// onnxruntime-web as a value handed in, not imported: the analysis Worker imports it at run time (from a bundled
// specifier or a URL the page resolved, see sources/workerOnnxRuntime.ts), so nothing it loads may import
// 'onnxruntime-web/wasm' statically. The page-wide `env` settings, applied to whichever module is given.
import type * as Ort from 'onnxruntime-web/wasm';

/** The module namespace of `onnxruntime-web/wasm`. */
export type OnnxRuntimeModule = typeof Ort;

export interface OnnxRuntimeOptions {
  /**
   * Where `ort-wasm-simd-threaded.{mjs,wasm}` are served: a folder URL ending in '/', or one URL per file as
   * onnxruntime-web's `env.wasm.wasmPaths` takes it. Default: left to onnxruntime-web, which resolves them next
   * to its module (your bundler copies them to your origin).
   */
  wasmPaths?: string | { wasm?: string; mjs?: string };
  /**
   * Worker threads for inference. Default: `env.wasm.numThreads` as the host app set it, else 1, or up to 4 where
   * `crossOriginIsolated` allows threads.
   */
  numThreads?: number;
}

/** The thread count used when none is chosen: threads only where SharedArrayBuffer is available. */
export function defaultThreadCount(): number {
  const isolated = (globalThis as { crossOriginIsolated?: boolean }).crossOriginIsolated === true;
  if (!isolated) return 1;
  const cores = (globalThis.navigator as Navigator | undefined)?.hardwareConcurrency ?? 1;
  return Math.max(1, Math.min(4, cores));
}

/**
 * Applies the options the caller gave to `ort`'s page-wide `env` (one per page, shared with the host app):
 * `wasmPaths` only when given; `numThreads` when given, or `defaultThreadCount()` while it is still at
 * onnxruntime-web's "auto" default (0); nothing else (log level, proxy, SIMD) is touched, so a host app's own
 * settings stand. Later calls take effect for sessions created after them.
 */
export function applyOnnxRuntimeOptions(ort: OnnxRuntimeModule, options: OnnxRuntimeOptions = {}): void {
  if (options.wasmPaths !== undefined) {
    ort.env.wasm.wasmPaths =
      typeof options.wasmPaths === 'string'
        ? options.wasmPaths
        : {
            ...(options.wasmPaths.wasm ? { wasm: options.wasmPaths.wasm } : {}),
            ...(options.wasmPaths.mjs ? { mjs: options.wasmPaths.mjs } : {}),
          };
  }
  if (options.numThreads !== undefined) ort.env.wasm.numThreads = options.numThreads;
  // onnxruntime-web's "auto" (0, its default) tries worker threads where it cannot have them (Node, a page without
  // SharedArrayBuffer): pick the count here, but only while nobody (the caller, the host app) has chosen one.
  else if (!ort.env.wasm.numThreads) ort.env.wasm.numThreads = defaultThreadCount();
}
