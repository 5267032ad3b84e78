// Stated limits for every FAP, and the constraints that keep a face physically possible: the lips never pass
// through each other and the lids close fully and no further. Applied last, after all layers are combined.

import { FAP_COUNT } from './fapTable.ts';
import type { FapValues } from './fapFrame.ts';

/**
 * [min, max] per FAP number, in FAP units (FAPU/1024, or 1e-5 rad). Chosen for a plausible human face, and wider
 * than every FAP tracked from real video (GRID s1: the paper pattern book, prepared test clips), which is plausible
 * by definition. The runtime's frames are clamped to these (`clampToFapLimits`), a face's pose too (`constrainFaps`).
 */
export const FAP_LIMITS: Readonly<Record<number, readonly [number, number]>> = (() => {
  const limits: Record<number, readonly [number, number]> = {};
  const set = (faps: number[], range: readonly [number, number]): void => {
    for (const fap of faps) limits[fap] = range;
  };
  set([3], [0, 1100]); // open_jaw (unidirectional): up to ~2.4 cm chin drop on the default face
  set([4, 8, 9, 51, 55, 56], [-700, 700]); // upper lip, MNS
  set([5, 10, 11, 52, 57, 58], [-1100, 700]); // lower lip, MNS: follows a wide-open jaw downwards
  set([6, 7, 53, 54], [-450, 450]); // corner stretch, MW
  set([12, 13, 59, 60], [-600, 600]); // corner raise, MNS
  set([14], [0, 500]); // thrust_jaw (unidirectional), MNS
  set([15], [-350, 350]); // shift_jaw, MW
  set([16, 17], [-500, 700]); // lip push, MNS
  // depress_chin, MNS. Tracked GRID s1 faces go to -374 (the paper pattern book's most open-mouthed centroid) and
  // -317 (MediaPipe frames of 12 test clips); -300 cut them off, -600 covers them with the lower lips' margin.
  set([18], [-600, 500]);
  set([19, 20], [-600, 1024]); // upper lids, IRISD: +1024 alone closes the eye (see the pair rule below)
  set([21, 22], [-500, 1024]); // lower lids, IRISD
  set([23, 24], [-50_000, 50_000]); // eyeball yaw, 1e-5 rad (±29°)
  set([25, 26], [-40_000, 40_000]); // eyeball pitch (±23°)
  set([27, 28], [-60, 60]); // eyeball thrust, ES
  set([29, 30], [-250, 350]); // pupil dilation, IRISD
  set([31, 32, 33, 34, 35, 36], [-300, 500]); // brow raise, ENS
  set([37, 38], [-100, 120]); // brow squeeze, ES: ±0.75 cm on the default face keeps the brows apart
  set([39, 40], [-100, 250]); // cheek puff, ES
  set([41, 42], [0, 350]); // cheek lift (unidirectional), ENS
  set([43], [-300, 300]); // tongue tip shift, MW
  set([44], [-500, 900]); // tongue tip raise, MNS
  set([45], [-300, 500]); // tongue tip thrust, MW
  set([46], [-400, 700]); // tongue body raise, MNS
  set([47], [0, 60_000]); // tongue roll (unidirectional), 1e-5 rad
  set([48], [-60_000, 60_000]); // head pitch (±34°)
  set([49], [-90_000, 90_000]); // head yaw (±52°)
  set([50], [-50_000, 50_000]); // head roll (±29°)
  set([61, 62, 63, 64], [-250, 250]); // nose, ENS
  set([65, 66, 67, 68], [-300, 300]); // ears, ENS (the default face has none)
  return limits;
})();

/**
 * Clamps every FAP to its `FAP_LIMITS` range and replaces a non-finite value by 0, in place: the plain per-FAP
 * clamp of the frames the runtime hands out (analyzeAudio, the CLI, SpeechFace). The pair rules depend on a face's
 * lip geometry and stay with `constrainFaps`. Every range holds 0, so easing to rest and interpolating between
 * clamped frames stay within the limits.
 */
export function clampToFapLimits(values: FapValues): FapValues {
  for (let fap = 1; fap <= FAP_COUNT; fap++) {
    const value = values[fap]!;
    const limit = FAP_LIMITS[fap];
    if (!Number.isFinite(value)) values[fap] = 0;
    else if (limit) values[fap] = Math.min(limit[1], Math.max(limit[0], value));
  }
  return values;
}

/** The neutral lip geometry that the no-crossing rule needs, in MNS FAP units (1024 = MNS0). */
export interface LipClearance {
  /** Gap between the inner lip contours at the middle (0 when the lips touch, as in the MPEG-4 neutral face). */
  readonly innerGap: number;
  /** How far the outer contour may travel towards its own inner contour (the lip's compressible height). */
  readonly upperCompression: number;
  readonly lowerCompression: number;
}

/** Inner-lip pairs that must not cross: [upper lip FAP (+ = down), lower lip FAP (+ = up)]. */
const INNER_LIP_PAIRS: readonly (readonly [number, number])[] = [
  [4, 5],
  [8, 10],
  [9, 11],
];
/** Outer lip FAP and its inner partner, per lip; the outer contour may not cross its own lip's inner contour. */
const OUTER_OVER_INNER: readonly (readonly [number, number, 'upper' | 'lower'])[] = [
  [51, 4, 'upper'],
  [55, 8, 'upper'],
  [56, 9, 'upper'],
  [52, 5, 'lower'],
  [57, 10, 'lower'],
  [58, 11, 'lower'],
];
/** Lid pairs, IRISD units: upper (+ = down) + lower (+ = up) ≤ 1024 keeps the lids from crossing. */
const LID_PAIRS: readonly (readonly [number, number])[] = [
  [19, 21],
  [20, 22],
];

/**
 * What a face applies: `clampToFapLimits` (every FAP to `FAP_LIMITS`, non-finite values to 0), then the pair
 * rules, in place. A pair that would cross is pulled back to contact, each side giving up in proportion to how far it pushed.
 */
export function constrainFaps(values: FapValues, lips: LipClearance): FapValues {
  clampToFapLimits(values);
  for (const [upper, lower] of INNER_LIP_PAIRS) limitPairSum(values, upper, lower, lips.innerGap);
  for (const [outer, inner, lip] of OUTER_OVER_INNER) {
    const allowed = lip === 'upper' ? lips.upperCompression : lips.lowerCompression;
    const excess = values[outer]! - values[inner]! - allowed;
    if (excess > 0) values[outer] = values[outer]! - excess;
  }
  for (const [upper, lower] of LID_PAIRS) limitPairSum(values, upper, lower, 1024);
  return values;
}

function limitPairSum(values: FapValues, a: number, b: number, maximum: number): void {
  const excess = values[a]! + values[b]! - maximum;
  if (excess <= 0) return;
  const pushA = Math.max(0, values[a]!);
  const pushB = Math.max(0, values[b]!);
  const total = pushA + pushB;
  // total >= excess > 0 whenever the sum exceeds a non-negative maximum.
  values[a] = values[a]! - (excess * pushA) / total;
  values[b] = values[b]! - (excess * pushB) / total;
}
