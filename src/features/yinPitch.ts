/**
 * F0 and voicing by YIN (de Cheveigné & Kawahara 2002, steps 1–5), a port of
 * `training/speechface_training/features/pitch.py`, causal and frame-local, float64. For a frame of W samples
 * starting at s, lags τ = 0..τmax+1 (τmax = ceil(fs/minHz)) reach back before the frame, never past its end:
 *   d(τ) = Σ_{j=s}^{s+W−1} (x[j] − x[j−τ])²;  d'(0) = 1, d'(τ) = d(τ)·τ / Σ_{u≤τ} d(u) (1 where that sum is 0);
 *   τ* = first τ in [τmin, τmax] with d' < threshold, moved on to the bottom of that dip, else the first argmin;
 *   parabolic refinement δ ∈ [−½, ½];  F0 = fs / (τ* + δ);  voiced ⇔ d'(τ*) < threshold and energy ≥ minEnergyDb.
 * Raw samples (no window, no pre-emphasis); zeros before the signal start.
 */
import { ComplexFft } from './fft.ts';
import type { PitchConfig } from './featureConfig.ts';

export interface YinEstimate {
  /** F0 estimate, Hz (also on unvoiced frames: the best candidate). */
  f0Hz: number;
  voiced: boolean;
  /** clip(1 − d'(τ*), 0, 1). */
  periodicity: number;
}

/**
 * Steps 1–2 on `historyFrame` [history + W] (sample j of the frame at index history + j, history ≥ maxLag + 1):
 * writes d'(τ) for τ = 0..maxLag+1 into `normalized` [maxLag + 2]. The direct sums, O(W·maxLag): the reference that
 * `YinDifference` (used by the feature extractor) is checked against.
 */
export function yinNormalizedDifference(
  historyFrame: Float64Array,
  windowLength: number,
  maxLag: number,
  normalized: Float64Array,
): Float64Array {
  const history = historyFrame.length - windowLength;
  for (let lag = 1; lag <= maxLag + 1; lag++) {
    normalized[lag] = directDifference(historyFrame, history, windowLength, lag);
  }
  cumulativeMeanNormalize(normalized, maxLag);
  return normalized;
}

/** d(τ) = Σ_{j=start}^{start+W−1} (x[j] − x[j−τ])², summed directly (start ≥ τ). */
function directDifference(historyFrame: Float64Array, start: number, windowLength: number, lag: number): number {
  let difference = 0;
  // Hot loop (W multiply-adds a lag): indices are in range by construction.
  for (let j = start; j < start + windowLength; j++) {
    const delta = historyFrame[j]! - historyFrame[j - lag]!;
    difference += delta * delta;
  }
  return difference;
}

/** d'(τ) for τ = 0..maxLag+1 into `normalized` from d(τ) in `normalized[1 ..]` (step 2, in place). */
function cumulativeMeanNormalize(normalized: Float64Array, maxLag: number): void {
  let cumulative = 0;
  normalized[0] = 1;
  for (let lag = 1; lag <= maxLag + 1; lag++) {
    const difference = normalized[lag]!;
    cumulative += difference;
    normalized[lag] = cumulative > 0 ? (difference * lag) / cumulative : 1;
  }
}

/** d(τ) under this fraction of the segment's energy is summed directly (FFT error there > ≈ 1e−8 relative). */
const EXACT_DIFFERENCE_FRACTION = 1e-7;

/**
 * Steps 1–2 as `yinNormalizedDifference` computes them, at a fraction of the cost, for frames of one window length
 * and lag range: d(τ) = Σa² + Σb_τ² − 2·Σ a·b_τ (a the frame, b_τ the W samples τ earlier), the energies from
 * prefix sums of squares and the cross terms for every lag from one FFT cross-correlation (size the power of two
 * ≥ maxLag + 1 + W: both real signals packed into one complex transform, the real inverse done by one of half the
 * size). d(τ) is summed directly wherever it is
 * too small for that rounding (under 1e−7 of the segment's energy: digital silence gives d = 0 exactly, as the
 * direct sum does); elsewhere the two agree to ≈ 1e−8 relative, far inside the golden tolerance. Scratch preallocated; no allocation per call.
 */
export class YinDifference {
  readonly windowLength: number;
  readonly maxLag: number;
  /** The transform size N, a power of two ≥ maxLag + 1 + W. */
  readonly size: number;
  private readonly fft: ComplexFft;
  /** N/2 points: the inverse transform of the real cross-correlation, even samples real, odd imaginary. */
  private readonly halfFft: ComplexFft;
  /** cos / sin(2πk / N), k = 0..N/2 − 1. */
  private readonly cosTable: Float64Array;
  private readonly sinTable: Float64Array;
  /** [maxLag + 1 + W + 1]: Σ of squares of the segment's first i samples. */
  private readonly prefixEnergy: Float64Array;
  /** [maxLag + 1 + W + 1]: how many of the segment's first i samples are not 0. */
  private readonly prefixNonzero: Int32Array;

  constructor(windowLength: number, maxLag: number) {
    this.windowLength = windowLength;
    this.maxLag = maxLag;
    const segment = maxLag + 1 + windowLength;
    let size = 1;
    while (size < segment) size *= 2;
    this.size = size;
    this.fft = new ComplexFft(size);
    this.halfFft = new ComplexFft(size / 2);
    this.cosTable = Float64Array.from({ length: size / 2 }, (_, k) => Math.cos((2 * Math.PI * k) / size));
    this.sinTable = Float64Array.from({ length: size / 2 }, (_, k) => Math.sin((2 * Math.PI * k) / size));
    this.prefixEnergy = new Float64Array(segment + 1);
    this.prefixNonzero = new Int32Array(segment + 1);
  }

  /** `yinNormalizedDifference(historyFrame, windowLength, maxLag, normalized)`, via the FFT. */
  normalizedDifference(historyFrame: Float64Array, normalized: Float64Array): Float64Array {
    const { windowLength, maxLag, fft, halfFft, cosTable, sinTable, prefixEnergy, prefixNonzero, size } = this;
    const { real, imaginary } = fft;
    const half = size / 2;
    const reach = maxLag + 1;
    const segment = reach + windowLength;
    // b = the segment [history − reach, history + W) as the real part, a = the frame as the imaginary part.
    const base = historyFrame.length - windowLength - reach;
    prefixEnergy[0] = 0;
    prefixNonzero[0] = 0;
    for (let i = 0; i < segment; i++) {
      const x = historyFrame[base + i]!;
      prefixEnergy[i + 1] = prefixEnergy[i]! + x * x;
      prefixNonzero[i + 1] = prefixNonzero[i]! + (x === 0 ? 0 : 1);
    }
    if (prefixNonzero[segment] === 0) {
      // Digital silence: every d(τ) is 0 exactly, as the direct sums give it, and so d'(τ) = 1.
      normalized.fill(1, 0, maxLag + 2);
      return normalized;
    }
    // Written in bit-reversed order (the transform's input order), zero-padded.
    const order = fft.bitReversed;
    real.fill(0);
    imaginary.fill(0);
    for (let i = 0; i < segment; i++) real[order[i]!] = historyFrame[base + i]!;
    for (let j = 0; j < windowLength; j++) imaginary[order[j]!] = historyFrame[base + reach + j]!;
    fft.forwardBitReversed();
    // With Z the DFT of b + i·a: B[k] = (Z[k] + conj Z[−k]) / 2, A[k] = (Z[k] − conj Z[−k]) / 2i; the
    // cross-correlation c[m] = Σ_j a[j]·b[j + m] is the inverse DFT of P = conj(A)·B, Hermitian (c is real):
    // P[k], k = 0..N/2, replaces Z[k] in place.
    for (let k = 0; k <= half; k++) {
      const mirror = (size - k) % size;
      const zr = real[k]!;
      const zi = imaginary[k]!;
      const cr = real[mirror]!;
      const ci = -imaginary[mirror]!;
      const br = 0.5 * (zr + cr);
      const bi = 0.5 * (zi + ci);
      const ar = 0.5 * (zi - ci);
      const ai = -0.5 * (zr - cr);
      real[k] = ar * br + ai * bi;
      imaginary[k] = ar * bi - ai * br;
    }
    // The real inverse by an N/2-point complex one: Y[k] = (P[k] + P[k + N/2]) + i·e^{2πik/N}·(P[k] − P[k + N/2]),
    // P[k + N/2] = conj P[N/2 − k], gives y[n] = N·(c[2n] + i·c[2n + 1]).
    const yr = halfFft.real;
    const yi = halfFft.imaginary;
    const halfOrder = halfFft.bitReversed;
    for (let k = 0; k < half; k++) {
      const pr = real[k]!;
      const pi = imaginary[k]!;
      const qr = real[half - k]!;
      const qi = -imaginary[half - k]!;
      const dr = pr - qr;
      const di = pi - qi;
      const c = cosTable[k]!;
      const sn = sinTable[k]!;
      const rr = dr * c - di * sn;
      const ri = dr * sn + di * c;
      const slot = halfOrder[k]!; // in the inverse's input order
      yr[slot] = pr + qr - ri;
      yi[slot] = pi + qi + rr;
    }
    halfFft.inverseBitReversed();
    const frameEnergy = prefixEnergy[segment]! - prefixEnergy[reach]!;
    const frameNonzero = prefixNonzero[segment]! - prefixNonzero[reach]!;
    // The rounding error of the FFT and of the prefix sums is ≈ 1e−16·log2(size) of the segment's energy, whatever
    // d is: where d falls below `exactBelow` (a near-perfect period, digital silence, or a near-silent frame after
    // loud history) it is summed directly, so those lags are exactly the direct sums.
    const exactBelow = EXACT_DIFFERENCE_FRACTION * prefixEnergy[segment]!;
    const frameStart = base + reach;
    for (let lag = 1; lag <= reach; lag++) {
      const start = reach - lag; // b_τ starts τ samples before the frame
      const laggedEnergy = prefixEnergy[start + windowLength]! - prefixEnergy[start]!;
      const cross = (start & 1) === 0 ? yr[start >> 1]! : yi[start >> 1]!;
      let difference = frameEnergy + laggedEnergy - (2 * cross) / size;
      if (difference < exactBelow) {
        // Both stretches all zeros: the direct sum is 0 without summing it.
        const silent = frameNonzero === 0 && prefixNonzero[start + windowLength] === prefixNonzero[start];
        difference = silent ? 0 : directDifference(historyFrame, frameStart, windowLength, lag);
      }
      normalized[lag] = difference;
    }
    cumulativeMeanNormalize(normalized, maxLag);
    return normalized;
  }
}

/** Steps 3–5 from d' [maxLag + 2] and the frame energy (dBFS). */
export function yinPick(
  normalized: Float64Array,
  energyDb: number,
  config: PitchConfig,
  sampleRateHz: number,
  minLag: number,
  maxLag: number,
): YinEstimate {
  const at = (lag: number) => normalized[lag] ?? 1;
  let chosen = -1;
  for (let lag = minLag; lag <= maxLag; lag++) {
    if (at(lag) < config.threshold) {
      chosen = lag;
      // On to the bottom of the dip: stop where d'(τ+1) ≥ d'(τ), or at τmax.
      while (chosen < maxLag && !(at(chosen + 1) >= at(chosen))) chosen++;
      break;
    }
  }
  if (chosen < 0) {
    chosen = minLag;
    for (let lag = minLag + 1; lag <= maxLag; lag++) if (at(lag) < at(chosen)) chosen = lag;
  }
  const before = at(chosen - 1);
  const centre = at(chosen);
  const after = at(chosen + 1);
  const curvature = before - 2 * centre + after;
  const shift = curvature > 0 ? (0.5 * (before - after)) / curvature : 0;
  const refined = chosen + Math.min(0.5, Math.max(-0.5, shift));
  return {
    f0Hz: sampleRateHz / refined,
    voiced: centre < config.threshold && energyDb >= config.minEnergyDb,
    periodicity: Math.min(1, Math.max(0, 1 - centre)),
  };
}

/** The network's F0 input: log2(F0 / referenceHz) (octaves) when voiced, unvoicedValue otherwise. */
export function f0Feature(estimate: YinEstimate, config: PitchConfig): number {
  return estimate.voiced ? Math.log2(estimate.f0Hz / config.referenceHz) : config.unvoicedValue;
}
