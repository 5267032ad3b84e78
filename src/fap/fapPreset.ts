// FAP presets: sparse sets of low-level FAP values (FAP units) that the high-level FAPs 1 and 2 stand for.

import { createFapValues, type FapValues } from './fapFrame.ts';
import { MIRRORED_FAP_PAIRS } from './mirroredFapPairs.ts';

/** FAP number → value in FAP units. */
export type FapPreset = Readonly<Record<number, number>>;

/**
 * Fills the lip FAPs a preset leaves out from the ones it gives, so presets can be written on the inner lip
 * only: the lip midpoints follow the middle (8, 9 ← 4; 10, 11 ← 5) at 85 %, the outer contour follows the
 * inner one (51-60 ← 4-13).
 */
export function expandLipPreset(core: FapPreset): FapPreset {
  const out: Record<number, number> = { ...core };
  const fill = (fap: number, from: number, scale: number): void => {
    if (out[fap] === undefined && out[from] !== undefined) out[fap] = out[from]! * scale;
  };
  fill(8, 4, 0.85);
  fill(9, 4, 0.85);
  fill(10, 5, 0.85);
  fill(11, 5, 0.85);
  fill(7, 6, 1);
  fill(13, 12, 1);
  for (let inner = 4; inner <= 13; inner++) fill(inner + 47, inner, 1);
  return out;
}

/** Mirrors a preset's left-side FAPs onto the right where the preset gives no right value (`MIRRORED_FAP_PAIRS`). */
export function symmetric(core: FapPreset): FapPreset {
  const out: Record<number, number> = { ...core };
  for (const [left, right] of MIRRORED_FAP_PAIRS)
    if (out[right] === undefined && out[left] !== undefined) out[right] = out[left]!;
  return out;
}

/** Writes `weight` × preset into `target` (adding to what is there). */
export function addPreset(target: FapValues, preset: FapPreset, weight: number): FapValues {
  if (weight === 0) return target;
  for (const key in preset) {
    const fap = Number(key);
    target[fap] = target[fap]! + preset[fap]! * weight;
  }
  return target;
}

export function presetValues(preset: FapPreset): FapValues {
  return addPreset(createFapValues(), preset, 1);
}
