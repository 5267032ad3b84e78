// The capture worklet's chunk plan for the shipped models' timings: every chunk ends exactly where an output frame
// becomes complete (one sample earlier it is not), so framing adds no wait, and the feature code emits the frames
// the plan counts on at those sample counts.
import { readdirSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { createModelFeatures } from '../../../src/inference/modelFeatures.ts';
import { parseSidecar, type ModelSidecar } from '../../../src/inference/sidecar.ts';
import { readFeatureTiming } from '../../../src/inference/readFeatureTiming.ts';
import { featureFrameCount, readyOutputFrameCount, type WindowTiming } from '../../../src/inference/windowTiming.ts';
import { captureChunkPlan, planChunkSamples } from '../../../src/sources/captureChunkPlan.ts';

const shippedPath = (name: string): URL => new URL(`../../../public/models/${name}.json`, import.meta.url);

function shipped(name: string): { sidecar: ModelSidecar; timing: WindowTiming } {
  const sidecar = parseSidecar(JSON.parse(readFileSync(shippedPath(name), 'utf8')), name);
  const timing = {
    ...readFeatureTiming(sidecar.features),
    pastFrames: sidecar.context.pastFrames,
    futureFrames: sidecar.context.futureFrames,
    outputFrameRateHz: sidecar.output.frameRateHz,
  };
  return { sidecar, timing };
}

/** Output frames complete once a stream holds `samples` samples. */
const completeFrames = (samples: number, timing: WindowTiming): number =>
  readyOutputFrameCount(featureFrameCount(samples, timing), timing);

/** The plan's first `count` chunk ends, samples since capture started. */
function chunkEnds(timing: WindowTiming, count: number): number[] {
  const plan = captureChunkPlan(timing);
  const ends: number[] = [];
  for (let k = 0, end = 0; k < count; k += 1) ends.push((end += planChunkSamples(plan, k)));
  return ends;
}

/** Every shipped model (each model sidecar in public/models, found there). */
const SHIPPED_NAMES = readdirSync(new URL('../../../public/models/', import.meta.url))
  .filter((file) => file.endsWith('.json'))
  .map((file) => file.slice(0, -'.json'.length))
  .filter(
    (name) =>
      (JSON.parse(readFileSync(shippedPath(name), 'utf8')) as { format?: string }).format === 'speechface-model',
  );

describe('the capture chunk plan', () => {
  it('is checked on the shipped default and paper models at least', () => {
    expect(SHIPPED_NAMES).toEqual(expect.arrayContaining(['default', 'paper']));
  });

  for (const name of SHIPPED_NAMES) {
    it(`ends every chunk where one more ${name} output frame is complete, and not a sample earlier`, () => {
      const { timing } = shipped(name);
      let frames = 0;
      for (const end of chunkEnds(timing, 500)) {
        expect(completeFrames(end - 1, timing)).toBe(frames);
        expect(completeFrames(end, timing)).toBeGreaterThan(frames);
        frames = completeFrames(end, timing);
      }
      expect(frames).toBeGreaterThanOrEqual(500);
    });
  }

  it('cuts the default model’s signal into one 40 ms chunk per output frame after the first', () => {
    const { timing } = shipped('default');
    const plan = captureChunkPlan(timing);
    expect(plan.chunkSamples.slice(plan.repeatFrom)).toEqual([640]);
    expect(plan.chunkSamples[0]).toBe(880); // 55 ms: the 52.5 ms look-ahead, frame 0's centre rounded to a hop
  });

  it('counts on feature frames the default feature code emits at each chunk end', () => {
    const { sidecar, timing } = shipped('default');
    const { features } = createModelFeatures(sidecar);
    const signal = Float32Array.from({ length: 16000 * 3 }, (_, i) => 0.3 * Math.sin(i * 0.05) * Math.sin(i * 0.001));
    let pushed = 0;
    let emitted = 0;
    for (const end of chunkEnds(timing, 60)) {
      emitted += features.push(signal.subarray(pushed, end)).length / features.dimension;
      pushed = end;
      expect(emitted).toBe(featureFrameCount(end, timing));
    }
  });
});
