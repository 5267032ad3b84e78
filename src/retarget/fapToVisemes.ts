// FAP frame → viseme weights by bounded least squares on the mouth FAPs against the MPEG-4 viseme presets
// (FAP 1), for avatars that only have visemes: the Oculus / OpenXR 15 and VRM's five vowels.

import type { FapValues } from '../fap/fapFrame.ts';
import { VISEME_PRESETS } from '../fap/visemes.ts';
import { BoundedLeastSquares } from './boundedLeastSquares.ts';

const MOUTH_FAPS = [3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17, 44, 45, 46, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60];
/** The jaw carries the openness; the tongue tells DD from kk from TH; equation weights per FAP. */
const EMPHASIS: Readonly<Record<number, number>> = { 3: 3, 44: 0.5, 45: 0.5, 46: 0.5 };

export class FapToVisemes {
  private readonly solver: BoundedLeastSquares;
  private readonly target: Float64Array;
  private readonly solution: Float64Array;
  /** Weights 0..1 of the chosen visemes, in the order of `visemes`. */
  readonly weights: Float64Array;

  /** @param visemes MPEG-4 viseme numbers (1-14) to solve for; 0 (silence) is 1 − their sum. */
  constructor(readonly visemes: readonly number[]) {
    const columns = visemes.map((viseme) =>
      MOUTH_FAPS.map((fap) => ((VISEME_PRESETS[viseme]![fap] ?? 0) / 1024) * (EMPHASIS[fap] ?? 1)),
    );
    this.solver = new BoundedLeastSquares(columns, 2e-3);
    this.target = new Float64Array(MOUTH_FAPS.length);
    this.solution = new Float64Array(visemes.length);
    this.weights = new Float64Array(visemes.length);
  }

  solve(values: FapValues): Float64Array {
    MOUTH_FAPS.forEach((fap, i) => (this.target[i] = (values[fap]! / 1024) * (EMPHASIS[fap] ?? 1)));
    this.solver.solve(this.target, this.solution);
    this.weights.set(this.solution);
    return this.weights;
  }

  /** Silence: what the other visemes leave. */
  get silence(): number {
    let sum = 0;
    for (const weight of this.weights) sum += weight;
    return Math.max(0, 1 - sum);
  }
}
