/**
 * Frame log energy in dBFS of the raw frame (not windowed, not pre-emphasised; energy.py `log_energy_db`):
 *   E = 10·log10(max(mean_n x[n]², 10^(floorDb/10))).
 * A sine of amplitude A over whole periods gives 20·log10(A) − 3.01 dB; digital silence gives `floorDb`.
 * Reads samples[start .. start + length).
 */
export function logEnergyDb(samples: ArrayLike<number>, start: number, length: number, floorDb: number): number {
  let sum = 0;
  for (let n = start; n < start + length; n++) {
    const value = samples[n] ?? 0;
    sum += value * value;
  }
  return 10 * Math.log10(Math.max(sum / length, 10 ** (floorDb / 10)));
}
