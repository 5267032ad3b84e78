import { describe, expect, it } from 'vitest';
import { ANTI_ALIASED_RESAMPLER_SPEC, resamplerLatencySeconds } from '../../../src/audio/resample/resamplerDesign.ts';
import { StreamingResampler } from '../../../src/audio/resample/StreamingResampler.ts';

describe('resamplerLatencySeconds', () => {
  it("equals a StreamingResampler's latencySeconds for the same rates and filter", () => {
    for (const [fromHz, toHz] of [
      [48000, 16000],
      [44100, 16000],
      [22050, 16000],
      [8000, 16000],
      [16000, 16000],
    ] as const) {
      expect(resamplerLatencySeconds(fromHz, toHz)).toBe(new StreamingResampler(fromHz, toHz).latencySeconds);
      expect(resamplerLatencySeconds(fromHz, toHz, ANTI_ALIASED_RESAMPLER_SPEC)).toBe(
        new StreamingResampler(fromHz, toHz, ANTI_ALIASED_RESAMPLER_SPEC).latencySeconds,
      );
    }
  });

  it('is 0 at equal rates and positive between different ones', () => {
    expect(resamplerLatencySeconds(16000, 16000)).toBe(0);
    expect(resamplerLatencySeconds(48000, 16000)).toBeGreaterThan(0);
  });
});
