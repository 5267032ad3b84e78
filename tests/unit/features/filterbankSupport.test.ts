import { describe, expect, it } from 'vitest';
import {
  bandPower,
  barkFilterbank,
  filterbankSupport,
  melFilterbank,
  parseFeatureConfig,
} from '../../../src/features/index.ts';
import { readGoldenFeatures } from './goldenFiles.ts';
import { randomGenerator } from './testSignals.ts';

const config = parseFeatureConfig(readGoldenFeatures('default'));
const bins = config.fftSize / 2 + 1;

/** Σ_k W[band, k]·P[k] over every bin, the dense product the support sum replaces. */
function denseSum(power: Float64Array, filterbank: Float64Array, band: number): number {
  let sum = 0;
  for (let k = 0; k < bins; k++) sum += (power[k] ?? 0) * (filterbank[band * bins + k] ?? 0);
  return sum;
}

describe('filterbankSupport and bandPower', () => {
  const filterbanks = {
    mel: melFilterbank(config.mel!, config.fftSize, config.sampleRateHz),
    bark: barkFilterbank(config.rastaPlp!, config.fftSize, config.sampleRateHz),
  };
  const bandCounts = { mel: config.mel!.bandCount, bark: config.rastaPlp!.bandCount };

  it.each(['mel', 'bark'] as const)('give exactly the dense sums of the %s filterbank', (name) => {
    const random = randomGenerator(3);
    const power = Float64Array.from({ length: bins }, () => random() ** 4);
    const support = filterbankSupport(filterbanks[name], bandCounts[name]);
    for (let band = 0; band < bandCounts[name]; band++) {
      expect(bandPower(power, filterbanks[name], support, band)).toBe(denseSum(power, filterbanks[name], band));
    }
  });

  it('spans from the first to the last nonzero weight of each band, and (0, 0) for a band of zeros', () => {
    const filterbank = new Float64Array([0, 0.5, 0, 0.25, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0]);
    expect(Array.from(filterbankSupport(filterbank, 3))).toEqual([1, 4, 0, 0, 0, 1]);
  });
});
