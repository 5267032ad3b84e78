/**
 * F0 and voicing by YIN (de Cheveigné & Kawahara 2002, steps 1–5), a port of
 * `training/speechface_training/features/pitch.py`, causal and frame-local, float64. For a frame of W samples
 * starting at s, lags τ = 0..τmax+1 (τmax = ceil(fs/minHz)) reach back before the frame, never past its end:
 *   d(τ) = Σ_{j=s}^{s+W−1} (x[j] − x[j−τ])²;  d'(0) = 1, d'(τ) = d(τ)·τ / Σ_{u≤τ} d(u) (1 where that sum is 0);
 *   τ* = first τ in [τmin, τmax] with d' < threshold, moved on to the bottom of that dip, else the first argmin;
 *   parabolic refinement δ ∈ [−½, ½];  F0 = fs / (τ* + δ);  voiced ⇔ d'(τ*) < threshold and energy ≥ minEnergyDb.
 * Raw samples (no window, no pre-emphasis); zeros before the signal start.
 */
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
 * writes d'(τ) for τ = 0..maxLag+1 into `normalized` [maxLag + 2].
 */
export function yinNormalizedDifference(
  historyFrame: Float64Array,
  windowLength: number,
  maxLag: number,
  normalized: Float64Array,
): Float64Array {
  const history = historyFrame.length - windowLength;
  let cumulative = 0;
  normalized[0] = 1;
  for (let lag = 1; lag <= maxLag + 1; lag++) {
    let difference = 0;
    // Hot loop (≈ 100k multiply-adds a frame at 16 kHz): indices are in range by construction.
    for (let j = history; j < history + windowLength; j++) {
      const delta = historyFrame[j]! - historyFrame[j - lag]!;
      difference += delta * delta;
    }
    cumulative += difference;
    normalized[lag] = cumulative > 0 ? (difference * lag) / cumulative : 1;
  }
  return normalized;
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
