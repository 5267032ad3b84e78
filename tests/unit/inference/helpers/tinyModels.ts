// Tiny random-weight ONNX models + sidecars, with the outputs Python onnxruntime gives on fixed inputs: committed
// fixtures (tests/fixtures/models/tiny-*), written by scripts/make-test-fixtures.py and checked fresh by the Python
// suite (training/tests/test_committed_test_fixtures.py).
import { readFileSync } from 'node:fs';

const MODELS = new URL('../../../fixtures/models/', import.meta.url);

export interface TinyModel {
  sidecar: Record<string, unknown>;
  onnx: Uint8Array;
  /** Fixed inputs `[batch, 6, 4]` and Python onnxruntime's outputs for them `[batch, outputs]`. */
  io: { inputs: number[]; outputs: number[]; batch: number };
}

export function tinyModel(name: 'tiny-direct' | 'tiny-pattern'): TinyModel {
  const read = (file: string) => readFileSync(new URL(file, MODELS));
  return {
    sidecar: JSON.parse(read(`${name}.json`).toString('utf8')) as Record<string, unknown>,
    onnx: new Uint8Array(read(`${name}.onnx`)),
    io: JSON.parse(read(`${name}-io.json`).toString('utf8')) as TinyModel['io'],
  };
}
