// onnxruntime-web configuration: wasm only; wasm files from where the caller says or, by default, next to
// onnxruntime-web's own module as the page's bundler serves it (the page's origin, never a CDN). Its `env` is
// page-wide: only what the caller asks for is set. The main thread's (and Node's) statically imported module; code
// the analysis Worker loads takes the module as a value (onnxRuntimeModule.ts).
import * as ort from 'onnxruntime-web/wasm';
import { applyOnnxRuntimeOptions, type OnnxRuntimeOptions } from './onnxRuntimeModule.ts';

export { defaultThreadCount, type OnnxRuntimeOptions } from './onnxRuntimeModule.ts';

/** `applyOnnxRuntimeOptions` on this module's onnxruntime-web; returns it. */
export function configureOnnxRuntime(options: OnnxRuntimeOptions = {}): typeof ort {
  applyOnnxRuntimeOptions(ort, options);
  return ort;
}

export { ort };
