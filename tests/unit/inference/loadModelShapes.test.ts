import { describe, expect, it, vi } from 'vitest';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { loadModel } from '../../../src/inference/loadModel.ts';
import { tinyModel } from './helpers/tinyModels.ts';

vi.setConfig({ testTimeout: 60_000 }); // the first test starts onnxruntime-web

describe('loading a network that another sidecar describes', () => {
  it('fails at load with MODEL_INCOMPATIBLE naming the shape when the window length differs', async () => {
    const { sidecar, onnx } = tinyModel('tiny-direct'); // its network takes [batch, 6, 4]
    const context = sidecar.context as { pastFrames: number; futureFrames: number };
    const longer = {
      ...sidecar,
      context: { ...context, pastFrames: context.pastFrames + 1 },
      input: { name: 'features', shape: ['batch', 7, 4] },
    };
    const error = await loadModel({ sidecar: longer, onnx, label: 'longer' }, { skipFeatureCheck: true }).catch(
      (e: unknown) => e,
    );
    expect(isSpeechFaceError(error, 'MODEL_INCOMPATIBLE')).toBe(true);
    expect(String(error)).toContain(`"features" of shape ["batch",6,4], the sidecar's model ["batch",7,4]`);
    expect(String(error)).toContain("longer's ONNX bytes");
  });

  it('fails at load when the network gives another number of outputs than the sidecar decodes', async () => {
    const { sidecar, onnx } = tinyModel('tiny-direct'); // 3 outputs, decoded directly to 3 FAPs
    const output = sidecar.output as { faps: number[] };
    const fewer = { ...sidecar, output: { ...output, faps: output.faps.slice(0, 2) } };
    const error = await loadModel({ sidecar: fewer, onnx }, { skipFeatureCheck: true }).catch((e: unknown) => e);
    expect(isSpeechFaceError(error, 'MODEL_INCOMPATIBLE')).toBe(true);
    expect(String(error)).toMatch(/"output" of shape .*3\], the sidecar's model \["batch",2\]/);
  });
});
