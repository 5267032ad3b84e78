// Property-based tests (fast-check, fixed seeds) of the FAP stream on both fixture models: any finite signal at any
// input rate, pushed in any chunks, gives the batch frames, every FAP finite and within FAP_LIMITS (analyzeAudio's
// and analyzeBlocks' frames themselves, and what a face applies).
import { readFileSync } from 'node:fs';
import fc from 'fast-check';
import { afterAll, beforeAll, describe, expect, it, vi } from 'vitest';
import { DEFAULT_LIP_CLEARANCE } from '../../../src/fap/faceDriver.ts';
import { constrainFaps, FAP_LIMITS } from '../../../src/fap/fapLimits.ts';
import { analyzeAudio, analyzeBlocks } from '../../../src/inference/analyzeAudio.ts';
import type { ModelFrame } from '../../../src/inference/fapStream.ts';
import { loadModel, type LoadedModel } from '../../../src/inference/loadModel.ts';

vi.setConfig({ testTimeout: 120_000 });

const models: Record<string, LoadedModel> = {};
beforeAll(async () => {
  for (const name of ['random-default', 'random-paper']) {
    const sidecar = new URL(`../../fixtures/models/${name}.json`, import.meta.url);
    models[name] = await loadModel({
      sidecar: JSON.parse(readFileSync(sidecar, 'utf8')),
      onnx: new Uint8Array(readFileSync(new URL(`${name}.onnx`, sidecar))),
    });
  }
});
afterAll(async () => {
  for (const model of Object.values(models)) await model.dispose();
});

/** Up to `maxSeconds` of audio: noise, a tone, silence or a square wave, at a level from −300 dBFS to full scale. */
function signalAt(rateHz: number, maxSeconds: number) {
  return fc
    .record({
      kind: fc.constantFrom('noise', 'tone', 'silence', 'square'),
      level: fc.constantFrom(1, 0.5, 1e-3, 1e-7, 1e-15),
      length: fc.integer({ min: 0, max: Math.round(maxSeconds * rateHz) }),
      seed: fc.integer({ min: 1, max: 2 ** 30 }),
      dc: fc.constantFrom(0, 0, 0.3),
    })
    .map(({ kind, level, length, seed, dc }) => {
      let state = seed;
      return Float32Array.from({ length }, (_, n) => {
        state = (state * 1103515245 + 12345) % 2 ** 31;
        const value =
          kind === 'noise'
            ? 2 * (state / 2 ** 31) - 1
            : kind === 'tone'
              ? Math.sin((2 * Math.PI * 190 * n) / rateHz)
              : kind === 'square'
                ? Math.floor(n / 37) % 2
                  ? 1
                  : -1
                : 0;
        return Math.max(-1, Math.min(1, dc + (1 - dc) * level * value));
      });
    });
}

/** Every FAP the model drives is finite and within FAP_LIMITS in the frame itself, and still once a face applies it. */
function expectWithinLimits(frames: readonly ModelFrame[], model: LoadedModel): void {
  for (const frame of frames) {
    const applied = constrainFaps(Float32Array.from(frame.values), DEFAULT_LIP_CLEARANCE);
    for (const fap of model.sidecar.output.faps) {
      const [low, high] = FAP_LIMITS[fap]!;
      expect(Number.isFinite(frame.values[fap]!)).toBe(true);
      expect(frame.values[fap]!).toBeGreaterThanOrEqual(low);
      expect(frame.values[fap]!).toBeLessThanOrEqual(high);
      expect(applied[fap]!).toBeGreaterThanOrEqual(low);
      expect(applied[fap]!).toBeLessThanOrEqual(high);
    }
  }
}

describe.each(['random-default', 'random-paper'])('the FAP stream of %s', (name) => {
  it('gives the batch frames for any signal, rate and chunking; finite and within FAP_LIMITS', async () => {
    const model = models[name]!;
    const input = fc
      .constantFrom(8000, 16000, 22050, 44100, 48000)
      .chain((rateHz) =>
        fc.tuple(
          fc.constant(rateHz),
          signalAt(rateHz, 1.5),
          fc.array(fc.integer({ min: 1, max: 9000 }), { maxLength: 8 }),
        ),
      );
    await fc.assert(
      fc.asyncProperty(input, async ([rateHz, samples, sizes]) => {
        const batch = await analyzeAudio(model, samples, rateHz);
        expectWithinLimits(batch, model);
        const chunks: Float32Array[] = [];
        let start = 0;
        for (const size of sizes) {
          chunks.push(samples.subarray(start, start + size));
          start = Math.min(samples.length, start + size);
        }
        chunks.push(samples.subarray(start));
        const streamed: ModelFrame[] = [];
        for await (const frames of analyzeBlocks(model, chunks, rateHz, { blockSamples: 3000 }))
          streamed.push(...frames);
        expectWithinLimits(streamed, model);
        expect(streamed.length).toBe(batch.length);
        // Inference batch sizes differ between the two runs: equal to float32 rounding through the model (the clamp
        // moves no two values further apart).
        streamed.forEach((frame, n) => {
          for (const fap of model.sidecar.output.faps)
            expect(Math.abs(frame.values[fap]! - batch[n]!.values[fap]!)).toBeLessThanOrEqual(1e-3);
        });
      }),
      { seed: 31, numRuns: 12 },
    );
  });
});
