// FAP frame → ARKit-52 weights: gaze directly from the eyeball angles, everything else by bounded least squares
// per face region (mouth and jaw, lids, brows, cheeks and nose) against the shapes' FAP signatures.

import type { FapValues } from '../fap/fapFrame.ts';
import { ARKIT_BLENDSHAPES, ARKIT_FAP_SIGNATURES, type ArkitBlendshape } from './arkitShapes.ts';
import { BoundedLeastSquares } from './boundedLeastSquares.ts';

interface Region {
  readonly faps: readonly number[];
  readonly shapes: readonly ArkitBlendshape[];
  /** Equation weight per FAP (default 1): the jaw matters more than any one lip point. */
  readonly emphasis?: Readonly<Record<number, number>>;
}

const MOUTH_FAPS = [3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60];

export const ARKIT_REGIONS: Readonly<Record<string, Region>> = {
  mouth: {
    faps: MOUTH_FAPS,
    shapes: [
      'jawOpen',
      'jawForward',
      'jawLeft',
      'jawRight',
      'mouthClose',
      'mouthFunnel',
      'mouthPucker',
      'mouthLeft',
      'mouthRight',
      'mouthSmileLeft',
      'mouthSmileRight',
      'mouthFrownLeft',
      'mouthFrownRight',
      'mouthDimpleLeft',
      'mouthDimpleRight',
      'mouthStretchLeft',
      'mouthStretchRight',
      'mouthRollLower',
      'mouthRollUpper',
      'mouthShrugLower',
      'mouthShrugUpper',
      'mouthPressLeft',
      'mouthPressRight',
      'mouthLowerDownLeft',
      'mouthLowerDownRight',
      'mouthUpperUpLeft',
      'mouthUpperUpRight',
    ],
    emphasis: { 3: 3, 14: 2, 15: 2 },
  },
  lidsLeft: { faps: [19, 21], shapes: ['eyeBlinkLeft', 'eyeSquintLeft', 'eyeWideLeft'] },
  lidsRight: { faps: [20, 22], shapes: ['eyeBlinkRight', 'eyeSquintRight', 'eyeWideRight'] },
  brows: {
    faps: [31, 32, 33, 34, 35, 36, 37, 38],
    shapes: ['browDownLeft', 'browDownRight', 'browInnerUp', 'browOuterUpLeft', 'browOuterUpRight'],
  },
  cheeksAndNose: {
    faps: [39, 40, 41, 42, 61, 62, 63, 64],
    shapes: ['cheekPuff', 'cheekSquintLeft', 'cheekSquintRight', 'noseSneerLeft', 'noseSneerRight'],
  },
};

/** FAP values → equation units: translations per 1024 (one FAPU0). */
const EQUATION_SCALE = 1 / 1024;

export type ArkitWeights = Record<ArkitBlendshape, number>;

/** The gaze shapes that also move the lids, and the lid FAPs (19-22) they move. */
const GAZE_SHAPES = ['eyeLookDownLeft', 'eyeLookUpLeft', 'eyeLookDownRight', 'eyeLookUpRight'] as const;
const LID_FAPS = [19, 20, 21, 22];

function clamp01(value: number): number {
  return Math.min(1, Math.max(0, value));
}

/** Each shape's index in ARKIT_BLENDSHAPES (and in `FapToArkit.shapeWeights`). */
const SHAPE_INDEX = Object.fromEntries(ARKIT_BLENDSHAPES.map((name, i) => [name, i])) as Record<
  ArkitBlendshape,
  number
>;

interface RegionSolver {
  region: Region;
  /** SHAPE_INDEX of each of the region's shapes. */
  shapes: Int32Array;
  solver: BoundedLeastSquares;
  weights: Float64Array;
  target: Float64Array;
}

export class FapToArkit {
  /** Weights 0..1 in ARKIT_BLENDSHAPES' order, from the last solve: a typed array, so no boxing per frame. */
  readonly shapeWeights = new Float64Array(ARKIT_BLENDSHAPES.length);
  /** The same weights by shape name, filled by `solve`. */
  readonly weights = Object.fromEntries(ARKIT_BLENDSHAPES.map((name) => [name, 0])) as ArkitWeights;
  private readonly residual = new Float64Array(69);
  private readonly regionSolvers: RegionSolver[] = [];

  constructor() {
    for (const region of Object.values(ARKIT_REGIONS)) {
      const columns = region.shapes.map((shape) =>
        region.faps.map(
          (fap) => (ARKIT_FAP_SIGNATURES[shape][fap] ?? 0) * EQUATION_SCALE * (region.emphasis?.[fap] ?? 1),
        ),
      );
      this.regionSolvers.push({
        region,
        shapes: Int32Array.from(region.shapes, (shape) => SHAPE_INDEX[shape]),
        solver: new BoundedLeastSquares(columns, 1e-3),
        weights: new Float64Array(region.shapes.length),
        target: new Float64Array(region.faps.length),
      });
    }
  }

  /** Solves the weights for one FAP frame (FAP units) as a record by shape name (filled from `shapeWeights`). */
  solve(values: FapValues): ArkitWeights {
    const weights = this.solveShapes(values);
    for (let i = 0; i < ARKIT_BLENDSHAPES.length; i++) this.weights[ARKIT_BLENDSHAPES[i]!] = weights[i]!;
    return this.weights;
  }

  /** Solves the weights for one FAP frame (FAP units) into `shapeWeights` and returns it. No allocation. */
  solveShapes(values: FapValues): Float64Array {
    const w = this.shapeWeights;
    const I = SHAPE_INDEX;
    // Gaze: FAP 23/24 yaw + = to the face's left for both eyes; 25/26 pitch + = down (1e-5 rad).
    w[I.eyeLookOutLeft] = clamp01(values[23]! / 60000);
    w[I.eyeLookInLeft] = clamp01(-values[23]! / 60000);
    w[I.eyeLookInRight] = clamp01(values[24]! / 60000);
    w[I.eyeLookOutRight] = clamp01(-values[24]! / 60000);
    w[I.eyeLookDownLeft] = clamp01(values[25]! / 40000);
    w[I.eyeLookUpLeft] = clamp01(-values[25]! / 40000);
    w[I.eyeLookDownRight] = clamp01(values[26]! / 40000);
    w[I.eyeLookUpRight] = clamp01(-values[26]! / 40000);
    w[I.tongueOut] = clamp01(values[45]! / ARKIT_FAP_SIGNATURES.tongueOut[45]!);
    // What the gaze shapes already do to the lids is not asked of the lid shapes again.
    this.residual.set(values);
    for (const shape of GAZE_SHAPES) {
      for (const fap of LID_FAPS) this.residual[fap]! -= (ARKIT_FAP_SIGNATURES[shape][fap] ?? 0) * w[I[shape]]!;
    }
    for (const { region, shapes, solver, weights, target } of this.regionSolvers) {
      for (let i = 0; i < region.faps.length; i++) {
        const fap = region.faps[i]!;
        target[i] = this.residual[fap]! * EQUATION_SCALE * (region.emphasis?.[fap] ?? 1);
      }
      solver.solve(target, weights);
      for (let i = 0; i < shapes.length; i++) w[shapes[i]!] = weights[i]!;
    }
    // ARKit's mouthClose only makes sense on top of jawOpen (it closes the lips of an open jaw).
    w[I.mouthClose] = Math.min(w[I.mouthClose]!, w[I.jawOpen]!);
    return w;
  }
}
