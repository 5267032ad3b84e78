import { describe, expect, it } from 'vitest';
import { configureOnnxRuntime, ort } from '../../../src/inference/onnxRuntime.ts';

describe("onnxruntime-web's page-wide env", () => {
  it('passes wasm paths and a thread count through to onnxruntime-web when given', () => {
    const before = { wasmPaths: ort.env.wasm.wasmPaths, numThreads: ort.env.wasm.numThreads };
    try {
      configureOnnxRuntime({ wasmPaths: '/assets/ort/', numThreads: 1 });
      expect(ort.env.wasm.wasmPaths).toBe('/assets/ort/');
      expect(ort.env.wasm.numThreads).toBe(1);
    } finally {
      ort.env.wasm.wasmPaths = before.wasmPaths;
      ort.env.wasm.numThreads = before.numThreads;
    }
  });

  it("picks one thread while onnxruntime-web's numThreads is still at its auto default (0), outside isolation", () => {
    const before = ort.env.wasm.numThreads;
    try {
      ort.env.wasm.numThreads = 0;
      configureOnnxRuntime({});
      expect(ort.env.wasm.numThreads).toBe(1);
    } finally {
      ort.env.wasm.numThreads = before;
    }
  });

  it("leaves a host app's own settings alone when no option asks to change them", () => {
    const before = { wasmPaths: ort.env.wasm.wasmPaths, numThreads: ort.env.wasm.numThreads, log: ort.env.logLevel };
    try {
      ort.env.wasm.wasmPaths = '/host/ort/';
      ort.env.wasm.numThreads = 3;
      ort.env.logLevel = 'verbose';
      configureOnnxRuntime({});
      expect(ort.env.wasm.wasmPaths).toBe('/host/ort/');
      expect(ort.env.wasm.numThreads).toBe(3);
      expect(ort.env.logLevel).toBe('verbose');
    } finally {
      ort.env.wasm.wasmPaths = before.wasmPaths;
      ort.env.wasm.numThreads = before.numThreads;
      ort.env.logLevel = before.log;
    }
  });
});
