import { describe, expect, it } from 'vitest';
import { REST_FAP_UNITS, SpeechOutputFrame } from './faceEntry.ts';

describe('SpeechOutputFrame (what SpeechFace.update returns)', () => {
  it('eases to rest with its time constant, frame-rate independently', () => {
    const eased = (frameRateHz: number): number => {
      const output = new SpeechOutputFrame([3], 0.08);
      output.frame.values[3] = 800;
      output.markModelDriven();
      for (let i = 0; i < frameRateHz / 10; i++) output.easeToRest(1 / frameRateHz); // 0.1 s
      return output.frame.values[3]!;
    };
    expect(eased(60)).toBeCloseTo(800 * Math.exp(-0.1 / 0.08), 2);
    expect(eased(240)).toBeCloseTo(eased(30), 2);
  });

  it('ends the ease at exactly 0 and undriven, not on a float32 subnormal, at any frame rate', () => {
    for (const frameRateHz of [20, 60, 144, 1000]) {
      const output = new SpeechOutputFrame([3, 5, 49], 0.08);
      output.frame.values.set([0, 0, 0, 1024, 0, -900], 0);
      output.frame.values[49] = 30_000;
      output.markModelDriven();
      for (let t = 0; t < 5; t += 1 / frameRateHz) output.easeToRest(1 / frameRateHz);
      for (const fap of [3, 5, 49]) {
        expect(output.frame.values[fap], `FAP ${fap} at ${frameRateHz} fps`).toBe(0);
        expect(output.frame.driven[fap]).toBe(0);
      }
    }
  });

  it('keeps a FAP driven until it is under REST_FAP_UNITS, and resets at once', () => {
    const output = new SpeechOutputFrame([3], 0.08);
    output.frame.values[3] = REST_FAP_UNITS * 4;
    output.markModelDriven();
    output.easeToRest(0.08); // × e⁻¹: still above rest
    expect(output.frame.driven[3]).toBe(1);
    output.easeToRest(0.08);
    expect(output.frame.driven[3]).toBe(0);
    output.frame.values[3] = 500;
    output.markModelDriven();
    output.reset();
    expect(output.frame.values[3]).toBe(0);
    expect(output.frame.driven[3]).toBe(0);
  });
});
