// The MPEG-4 neutral face from the MediaPipe canonical face. The canonical mesh has its lips 0.55 cm apart and
// its eyes 0.67 cm open (NOTES.md section 5), which is not the MPEG-4 neutral face (lips in contact, lids
// tangent to the iris). We close the lips where the inner contours meet at their mean, and open the lids so
// that the opening is EYE_OPENING_CM, with smooth falloffs so that the skin around follows.

import { CANONICAL_CONTOURS, CANONICAL_LANDMARK_COUNT, CANONICAL_POSITIONS } from './canonicalFaceData.ts';
import { ContourProfile, raisedCosine } from './landmarkGeometry.ts';

/** Upper-to-lower lid distance at the pupil in the neutral face, cm (the canonical face has 0.67). */
export const EYE_OPENING_CM = 0.95;
/** Share of the extra eye opening taken by the upper lid (the lower lid moves little in real faces). */
const UPPER_LID_SHARE = 0.7;
/** How far above / below a contour the lip closure and lid opening still move the skin, cm. */
const LIP_FALLOFF_CM = { upper: 1.2, lower: 1.6 };
const LID_FALLOFF_CM = { upper: 0.9, lower: 0.6 };

/** The neutral face's 478 landmark positions, [478, 3] flattened, cm. */
export function neutralLandmarkPositions(): Float32Array {
  const source = Float32Array.from(CANONICAL_POSITIONS);
  const out = Float32Array.from(source);
  closeLips(source, out);
  openEye(source, out, 'left');
  openEye(source, out, 'right');
  return out;
}

function closeLips(source: Float32Array, out: Float32Array): void {
  const upper = new ContourProfile(source, 'lipsInnerUpper');
  const lower = new ContourProfile(source, 'lipsInnerLower');
  const upperRim = new Set<number>(CANONICAL_CONTOURS.lipsInnerUpper);
  const lowerRim = new Set<number>(CANONICAL_CONTOURS.lipsInnerLower);
  for (let i = 0; i < CANONICAL_LANDMARK_COUNT; i++) {
    const x = source[3 * i]!;
    const y = source[3 * i + 1]!;
    if (x < upper.minX || x > upper.maxX) continue;
    const yUpper = upper.yAt(x);
    const yLower = lower.yAt(x);
    const halfGap = (yUpper - yLower) / 2;
    if (halfGap <= 0) continue;
    const yMid = (yUpper + yLower) / 2;
    // A landmark on both rims (the corners) does not move; above the mid line it belongs to the upper lip.
    if (upperRim.has(i) && lowerRim.has(i)) continue;
    const isUpper = upperRim.has(i) || (!lowerRim.has(i) && y > yMid);
    const falloff = isUpper
      ? raisedCosine(Math.max(0, y - yUpper), LIP_FALLOFF_CM.upper)
      : raisedCosine(Math.max(0, yLower - y), LIP_FALLOFF_CM.lower);
    out[3 * i + 1] = y + (isUpper ? -halfGap : halfGap) * falloff;
  }
}

function openEye(source: Float32Array, out: Float32Array, side: 'left' | 'right'): void {
  const upperName = side === 'left' ? 'leftEyeUpper' : 'rightEyeUpper';
  const lowerName = side === 'left' ? 'leftEyeLower' : 'rightEyeLower';
  const upper = new ContourProfile(source, upperName);
  const lower = new ContourProfile(source, lowerName);
  const pupil = side === 'left' ? 473 : 468;
  const pupilX = source[3 * pupil]!;
  const opening = upper.yAt(pupilX) - lower.yAt(pupilX);
  const scale = EYE_OPENING_CM / opening - 1;
  const upperRim = new Set<number>(CANONICAL_CONTOURS[upperName]);
  const lowerRim = new Set<number>(CANONICAL_CONTOURS[lowerName]);
  const pupils = side === 'left' ? [473, 474, 475, 476, 477] : [468, 469, 470, 471, 472];
  for (let i = 0; i < CANONICAL_LANDMARK_COUNT; i++) {
    if (pupils.includes(i)) continue;
    const x = source[3 * i]!;
    const y = source[3 * i + 1]!;
    if (x < upper.minX || x > upper.maxX) continue;
    const yUpper = upper.yAt(x);
    const yLower = lower.yAt(x);
    const extra = (yUpper - yLower) * scale;
    if (upperRim.has(i) && lowerRim.has(i)) continue;
    const isUpper = upperRim.has(i) || (!lowerRim.has(i) && y > (yUpper + yLower) / 2);
    // Only the lid skin moves: the brow above and the cheek below stay.
    const falloff = isUpper
      ? raisedCosine(Math.max(0, y - yUpper), LID_FALLOFF_CM.upper)
      : raisedCosine(Math.max(0, yLower - y), LID_FALLOFF_CM.lower);
    const shift = isUpper ? extra * UPPER_LID_SHARE : -extra * (1 - UPPER_LID_SHARE);
    out[3 * i + 1] = y + shift * falloff;
  }
}
