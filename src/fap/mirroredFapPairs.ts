/**
 * Left/right FAP pairs whose equal values make a symmetric face: [left FAP, right FAP]. Each pair moves mirrored
 * feature points with mirrored directions (faps.tsv: e.g. 6 stretches the left inner corner left, 7 the right one
 * right; 37/38 both squeeze toward the midline). Eyeball yaw 23/24 is left out: both turn the same way.
 */
export const MIRRORED_FAP_PAIRS = [
  [6, 7],
  [8, 9],
  [10, 11],
  [12, 13],
  [19, 20],
  [21, 22],
  [31, 32],
  [33, 34],
  [35, 36],
  [37, 38],
  [39, 40],
  [41, 42],
  [53, 54],
  [55, 56],
  [57, 58],
  [59, 60],
  [61, 62],
] as const satisfies readonly (readonly [number, number])[];
