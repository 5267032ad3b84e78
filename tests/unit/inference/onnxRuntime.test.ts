import { afterEach, describe, expect, it } from 'vitest';
import { configureOnnxRuntime, defaultThreadCount, ort } from '../../../src/inference/onnxRuntime.ts';

const scope = globalThis as { crossOriginIsolated?: boolean };

describe('onnxruntime-web configuration', () => {
  afterEach(() => {
    delete scope.crossOriginIsolated;
  });

  it('uses one thread where the page is not cross-origin isolated (no SharedArrayBuffer)', () => {
    scope.crossOriginIsolated = false;
    expect(defaultThreadCount()).toBe(1);
  });

  it('uses threads, one per core up to 4, where the page is cross-origin isolated', () => {
    scope.crossOriginIsolated = true;
    const withCores = (cores: number): number => {
      Object.defineProperty(globalThis, 'navigator', { value: { hardwareConcurrency: cores }, configurable: true });
      return defaultThreadCount();
    };
    const original = Object.getOwnPropertyDescriptor(globalThis, 'navigator');
    try {
      expect(withCores(2)).toBe(2);
      expect(withCores(16)).toBe(4);
    } finally {
      if (original) Object.defineProperty(globalThis, 'navigator', original);
      else delete (globalThis as { navigator?: unknown }).navigator;
    }
  });

  it('passes wasm paths through to onnxruntime-web', () => {
    const before = ort.env.wasm.wasmPaths;
    configureOnnxRuntime({ wasmPaths: '/assets/ort/', numThreads: 1 });
    expect(ort.env.wasm.wasmPaths).toBe('/assets/ort/');
    expect(ort.env.wasm.numThreads).toBe(1);
    ort.env.wasm.wasmPaths = before;
  });
});
