import { describe, expect, it, vi } from 'vitest';
import { parseSidecar } from '../../../src/inference/sidecar.ts';
import { tinyModel } from './helpers/tinyModels.ts';

// The first test exports the tiny models with Python (a few seconds).
vi.setConfig({ testTimeout: 30_000 });

describe('sidecar parsing', () => {
  it('reads an exported sidecar', () => {
    const sidecar = parseSidecar(tinyModel('tiny-pattern').sidecar);
    expect(sidecar.decode).toEqual({ kind: 'binary_pattern', bits: 3 });
    expect(sidecar.patterns?.centroids.length).toBe(5);
    expect(sidecar.context).toEqual({ pastFrames: 3, futureFrames: 2 });
  });

  it('refuses another format version, naming it', () => {
    const json = { ...tinyModel('tiny-direct').sidecar, formatVersion: 2 };
    expect(() => parseSidecar(json, 'x.json')).toThrow(/MODEL_INCOMPATIBLE: x\.json: "formatVersion" is 2/);
  });

  it('refuses an input shape that disagrees with the context', () => {
    const json = { ...tinyModel('tiny-direct').sidecar, context: { pastFrames: 2, futureFrames: 2 } };
    expect(() => parseSidecar(json)).toThrow(/"input.shape".*expected \["batch", 5, 4\]/);
  });

  it('reads a streaming model entry and refuses one whose state shape is not [positions, channels]', () => {
    const streaming = { modelFile: 'tiny.streaming.onnx', framesPerOutput: 4, stateShape: [14, 64] };
    expect(parseSidecar({ ...tinyModel('tiny-direct').sidecar, streaming }).streaming).toEqual(streaming);
    const flat = { ...streaming, stateShape: [896] };
    expect(() => parseSidecar({ ...tinyModel('tiny-direct').sidecar, streaming: flat }, 'x.json')).toThrow(
      /x\.json: "streaming.stateShape" has 1 sizes; it is \[positions, channels\]/,
    );
  });

  it('refuses a non-finite normalisation statistic', () => {
    const json = {
      ...tinyModel('tiny-direct').sidecar,
      normalization: { kind: 'global', mean: [0, 0, 0, 0], std: [1, 0, 1, 1] },
    };
    expect(() => parseSidecar(json)).toThrow(/normalization.std/);
  });

  it('refuses a decode kind it does not implement', () => {
    const json = { ...tinyModel('tiny-direct').sidecar, decode: { kind: 'viterbi' } };
    expect(() => parseSidecar(json)).toThrow(/"decode.kind" is "viterbi"/);
  });
});
