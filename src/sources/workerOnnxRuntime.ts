// How the analysis Worker gets onnxruntime-web. A Worker sees no import map (import maps apply to the document
// only), so on a page without a bundler its bare `onnxruntime-web/wasm` cannot resolve; the main thread resolves it
// (import.meta.resolve honours the page's import map) or the caller names it (`onnxRuntimeUrl`), and the Worker
// imports that URL. Under a bundler the bare import is bundled into the Worker and the URL is not needed.
import { SpeechFaceError } from '../errors.ts';
import type { OnnxRuntimeModule } from '../inference/onnxRuntimeModule.ts';

/** Where the Worker may find onnxruntime-web's module (absolute URLs). */
export interface OnnxRuntimeLocation {
  /** The caller's `onnxRuntimeUrl`: the only module tried when given. */
  url?: string;
  /** What the page resolved `onnxruntime-web/wasm` to (its import map), tried when the bare import fails. */
  resolvedUrl?: string;
}

/** The fix of every failure to import onnxruntime-web in the Worker. */
const FIX =
  "set the onnxRuntimeUrl option (the element's configure({ onnxRuntimeUrl })) to the URL of onnxruntime-web's " +
  'dist/ort.wasm.bundle.min.mjs on your origin, or an import map entry for "onnxruntime-web/wasm", or ' +
  'analysisThread: "main"';

/** `onnxruntime-web/wasm` as the page names it: its import map's URL, or undefined where nothing resolves it. */
export function resolveOnnxRuntimeUrl(): string | undefined {
  try {
    const resolve = (import.meta as { resolve?: (specifier: string) => string }).resolve;
    if (typeof resolve !== 'function') return undefined;
    const url = new URL(resolve('onnxruntime-web/wasm'));
    // A bundler's dev server may hand back its own path; only a URL a Worker can import is of use.
    return url.protocol === 'http:' || url.protocol === 'https:' || url.protocol === 'file:' ? url.href : undefined;
  } catch {
    return undefined; // no import map entry: a bundler resolves it, or nothing does
  }
}

/**
 * onnxruntime-web's module for the Worker: `location.url` when given; else the bare import (what a bundler bundled),
 * then `location.resolvedUrl`. Throws MODEL_LOAD_FAILED naming what was tried and the fix.
 */
export async function importOnnxRuntime(
  location: OnnxRuntimeLocation,
  importUrl: (url: string) => Promise<unknown> = (url) => import(/* @vite-ignore */ /* webpackIgnore: true */ url),
  importBundled: () => Promise<unknown> = () => import('onnxruntime-web/wasm'),
): Promise<OnnxRuntimeModule> {
  const tried: string[] = [];
  const attempt = async (label: string, load: () => Promise<unknown>): Promise<OnnxRuntimeModule | undefined> => {
    try {
      const module = (await load()) as Partial<OnnxRuntimeModule> | undefined;
      if (typeof module?.InferenceSession?.create === 'function' && module.env) return module as OnnxRuntimeModule;
      tried.push(`${label} is not onnxruntime-web (it exports no InferenceSession)`);
    } catch (error) {
      tried.push(`${label} failed to import (${String(error)})`);
    }
    return undefined;
  };
  const found = location.url
    ? await attempt(`onnxRuntimeUrl ${location.url}`, () => importUrl(location.url!))
    : ((await attempt('"onnxruntime-web/wasm" (a Worker sees no import map)', importBundled)) ??
      (location.resolvedUrl
        ? await attempt(`${location.resolvedUrl} (the page's import map)`, () => importUrl(location.resolvedUrl!))
        : undefined));
  if (found) return found;
  throw new SpeechFaceError(
    'MODEL_LOAD_FAILED',
    `the analysis worker could not import onnxruntime-web: ${tried.join('; ')}; ${FIX}`,
  );
}
