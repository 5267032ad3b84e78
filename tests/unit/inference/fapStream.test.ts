import { describe, expect, it, vi } from 'vitest';
import { analyzeAudio, analyzeRawAudio, createFapStream } from '../../../src/inference/analyzeAudio.ts';
import { loadModel } from '../../../src/inference/loadModel.ts';
import { outputFrameCount } from '../../../src/inference/windowTiming.ts';
import { frameStatistics, identityNormalizer } from './helpers/testFeatures.ts';
import { tinyModel } from './helpers/tinyModels.ts';

/** A deterministic test signal at 8 kHz: a chirp in bursts, 1.3 s. */
function signal(): Float32Array {
  const samples = new Float32Array(10_400);
  for (let i = 0; i < samples.length; i += 1)
    samples[i] = (Math.floor(i / 2000) % 2 === 0 ? 0.5 : 0.02) * Math.sin((i * (1 + i / 4000)) / 5);
  return samples;
}

const testFeatures = () => ({ features: frameStatistics(160, 80), normalizer: identityNormalizer });

// The first test exports the tiny models with Python (a few seconds).
vi.setConfig({ testTimeout: 30_000 });

describe('the FAP stream', () => {
  for (const name of ['tiny-direct', 'tiny-pattern'] as const) {
    it(`gives the batch frames whatever the chunking (${name})`, async () => {
      const { sidecar, onnx } = tinyModel(name);
      const model = await loadModel({ sidecar, onnx }, { skipFeatureCheck: true });
      const samples = signal();
      // The stream's frames are the raw ones (analyzeAudio clamps them to FAP_LIMITS; tiny-pattern goes below 0 on FAP 3).
      const batch = await analyzeRawAudio(model, samples, 8000, { features: testFeatures() });
      expect(batch.length).toBe(outputFrameCount(samples.length, model.timing));
      const stream = createFapStream(model, { features: testFeatures() });
      const streamed = [];
      let offset = 0;
      let seed = 7;
      while (offset < samples.length) {
        seed = (seed * 1103515245 + 12345) % 2 ** 31;
        const size = 1 + (seed % 700);
        streamed.push(...(await stream.push(samples.subarray(offset, offset + size))));
        offset += size;
      }
      streamed.push(...(await stream.flush()));
      expect(streamed.length).toBe(batch.length);
      streamed.forEach((frame, n) => {
        expect(frame.index).toBe(n);
        expect(frame.time).toBeCloseTo(n / 25, 9);
        for (const fap of [3, 4, 5]) expect(frame.values[fap]).toBeCloseTo(batch[n]!.values[fap]!, 4);
      });
      await model.dispose();
    });
  }

  it('emits a frame only once its look-ahead has arrived', async () => {
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const model = await loadModel({ sidecar, onnx }, { skipFeatureCheck: true });
    const stream = createFapStream(model, { features: testFeatures() });
    // 0.5 s = 4000 samples = 49 frames; frame n needs c_n + 2 <= 48, c_n = round((320 n − 80)/80) → n <= 11.
    const frames = await stream.push(signal().subarray(0, 4000));
    expect(frames.length).toBe(12);
    await model.dispose();
  });

  it('refuses audio outside [-1, 1] with SAMPLES_OUT_OF_RANGE', async () => {
    const { sidecar, onnx } = tinyModel('tiny-direct');
    const model = await loadModel({ sidecar, onnx }, { skipFeatureCheck: true });
    const loud = Float32Array.from([0, 0.5, 3]);
    await expect(analyzeAudio(model, loud, 8000, { features: testFeatures() })).rejects.toThrow(
      /SAMPLES_OUT_OF_RANGE: the audio: sample 2 is 3/,
    );
    await model.dispose();
  });
});
