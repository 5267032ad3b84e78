/**
 * Band sums over a filterbank's nonzero weights only. Mel triangles and Bark critical bands each cover a small
 * part of the spectrum, so a dense [bands, bins] product spends most of its multiply-adds on zeros; skipping them
 * gives the very same float64 sums (a zero weight adds an exact 0), at a fraction of the cost.
 */

/**
 * The nonzero span of each row of `filterbank` [bandCount, bins] row-major: [bandCount, 2], row b holding the first
 * bin with a nonzero weight and one past the last (0, 0 for a row of zeros).
 */
export function filterbankSupport(filterbank: Float64Array, bandCount: number): Uint32Array {
  const bins = filterbank.length / bandCount;
  const support = new Uint32Array(2 * bandCount);
  for (let b = 0; b < bandCount; b++) {
    let first = bins;
    let end = 0;
    for (let k = 0; k < bins; k++) {
      if (filterbank[b * bins + k] !== 0) {
        first = Math.min(first, k);
        end = k + 1;
      }
    }
    support[2 * b] = first < end ? first : 0;
    support[2 * b + 1] = end;
  }
  return support;
}

/** Σ_k W[band, k]·P[k] over the band's support: `power` [bins], `filterbank` [bands, bins], `support` [bands, 2]. */
export function bandPower(power: Float64Array, filterbank: Float64Array, support: Uint32Array, band: number): number {
  const bins = power.length;
  const row = band * bins;
  const end = support[2 * band + 1]!;
  let sum = 0;
  // Hot loop: indices are in range by construction.
  for (let k = support[2 * band]!; k < end; k++) sum += power[k]! * filterbank[row + k]!;
  return sum;
}
