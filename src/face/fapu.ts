// Face animation parameter units (FAPU0) measured on a neutral face, as MPEG-4 defines them (NOTES.md section 2).

import { FDP_LANDMARK } from './canonicalFaceData.ts';
import { landmarkAt } from './landmarkGeometry.ts';

/** The five FAPU0 distances, in the face's length unit (cm for the default face's mesh). FAP value 1024 = FAPU0. */
export interface Fapu0 {
  /** Iris diameter = upper-to-lower lid distance in the neutral face: 3.1.y − 3.3.y (mean of both eyes). */
  readonly IRISD0: number;
  /** Eye separation, pupil to pupil: 3.5.x − 3.6.x. */
  readonly ES0: number;
  /** Eye to nose: mean pupil y − 9.15.y. */
  readonly ENS0: number;
  /** Mouth to nose: 9.15.y − 2.2.y. */
  readonly MNS0: number;
  /** Mouth width, outer corners: 8.3.x − 8.4.x. */
  readonly MW0: number;
}

function fdp(positions: ArrayLike<number>, point: string): [number, number, number] {
  const index = FDP_LANDMARK[point];
  if (index === undefined) throw new Error(`FDP ${point} has no landmark`);
  return landmarkAt(positions, index);
}

/** Measures FAPU0 on [478, 3] landmark positions of a neutral face. */
export function measureFapu0(positions: ArrayLike<number>): Fapu0 {
  const irisLeft = fdp(positions, '3.1')[1] - fdp(positions, '3.3')[1];
  const irisRight = fdp(positions, '3.2')[1] - fdp(positions, '3.4')[1];
  const pupilY = (fdp(positions, '3.5')[1] + fdp(positions, '3.6')[1]) / 2;
  return {
    IRISD0: (irisLeft + irisRight) / 2,
    ES0: fdp(positions, '3.5')[0] - fdp(positions, '3.6')[0],
    ENS0: pupilY - fdp(positions, '9.15')[1],
    MNS0: fdp(positions, '9.15')[1] - fdp(positions, '2.2')[1],
    MW0: fdp(positions, '8.3')[0] - fdp(positions, '8.4')[0],
  };
}
