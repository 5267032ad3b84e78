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

export class FapToArkit {
  private readonly solvers = new Map<
    string,
    { region: Region; solver: BoundedLeastSquares; weights: Float64Array; target: Float64Array }
  >();
  readonly weights: ArkitWeights = Object.fromEntries(ARKIT_BLENDSHAPES.map((name) => [name, 0])) as ArkitWeights;
  private readonly residual = new Float64Array(69);
  /** `solvers`' values, as an array: iterating a Map allocates an iterator per frame. */
  private readonly regionSolvers: {
    region: Region;
    solver: BoundedLeastSquares;
    weights: Float64Array;
    target: Float64Array;
  }[] = [];

  constructor() {
    for (const [name, region] of Object.entries(ARKIT_REGIONS)) {
      const columns = region.shapes.map((shape) =>
        region.faps.map(
          (fap) => (ARKIT_FAP_SIGNATURES[shape][fap] ?? 0) * EQUATION_SCALE * (region.emphasis?.[fap] ?? 1),
        ),
      );
      this.solvers.set(name, {
        region,
        solver: new BoundedLeastSquares(columns, 1e-3),
        weights: new Float64Array(region.shapes.length),
        target: new Float64Array(region.faps.length),
      });
    }
    this.regionSolvers.push(...this.solvers.values());
  }

  /** Solves the weights for one FAP frame (FAP units); returns `this.weights`. No allocation. */
  solve(values: FapValues): ArkitWeights {
    const w = this.weights;
    // Gaze: FAP 23/24 yaw + = to the face's left for both eyes; 25/26 pitch + = down (1e-5 rad).
    w.eyeLookOutLeft = clamp01(values[23]! / 60000);
    w.eyeLookInLeft = clamp01(-values[23]! / 60000);
    w.eyeLookInRight = clamp01(values[24]! / 60000);
    w.eyeLookOutRight = clamp01(-values[24]! / 60000);
    w.eyeLookDownLeft = clamp01(values[25]! / 40000);
    w.eyeLookUpLeft = clamp01(-values[25]! / 40000);
    w.eyeLookDownRight = clamp01(values[26]! / 40000);
    w.eyeLookUpRight = clamp01(-values[26]! / 40000);
    w.tongueOut = clamp01(values[45]! / ARKIT_FAP_SIGNATURES.tongueOut[45]!);
    // What the gaze shapes already do to the lids is not asked of the lid shapes again.
    this.residual.set(values);
    for (const shape of GAZE_SHAPES) {
      for (const fap of LID_FAPS) this.residual[fap]! -= (ARKIT_FAP_SIGNATURES[shape][fap] ?? 0) * w[shape];
    }
    for (const { region, solver, weights, target } of this.regionSolvers) {
      for (let i = 0; i < region.faps.length; i++) {
        const fap = region.faps[i]!;
        target[i] = this.residual[fap]! * EQUATION_SCALE * (region.emphasis?.[fap] ?? 1);
      }
      solver.solve(target, weights);
      for (let i = 0; i < region.shapes.length; i++) w[region.shapes[i]!] = weights[i]!;
    }
    // ARKit's mouthClose only makes sense on top of jawOpen (it closes the lips of an open jaw).
    w.mouthClose = Math.min(w.mouthClose, w.jawOpen);
    return w;
  }
}
