// Reading the canonical landmarks: positions by index, and contours as functions of x.

import { CANONICAL_CONTOURS, type CanonicalContourName } from './canonicalFaceData.ts';

export type Vec3 = [number, number, number];

/** Landmark `index` of a [landmarks, 3] flattened position array. */
export function landmarkAt(positions: ArrayLike<number>, index: number): Vec3 {
  return [positions[3 * index]!, positions[3 * index + 1]!, positions[3 * index + 2]!];
}

/**
 * A contour sampled as y(x) and z(x), piecewise linear between its landmarks, held constant beyond its ends.
 * The contours run from the face's right to its left, so x increases along them.
 */
export class ContourProfile {
  readonly xs: number[];
  readonly ys: number[];
  readonly zs: number[];

  constructor(positions: ArrayLike<number>, name: CanonicalContourName) {
    const points = CANONICAL_CONTOURS[name].map((index) => landmarkAt(positions, index));
    points.sort((a, b) => a[0] - b[0]);
    this.xs = points.map((p) => p[0]);
    this.ys = points.map((p) => p[1]);
    this.zs = points.map((p) => p[2]);
  }

  get minX(): number {
    return this.xs[0]!;
  }

  get maxX(): number {
    return this.xs[this.xs.length - 1]!;
  }

  yAt(x: number): number {
    return interpolate(this.xs, this.ys, x);
  }

  zAt(x: number): number {
    return interpolate(this.xs, this.zs, x);
  }
}

function interpolate(xs: readonly number[], values: readonly number[], x: number): number {
  const last = xs.length - 1;
  if (x <= xs[0]!) return values[0]!;
  if (x >= xs[last]!) return values[last]!;
  let i = 1;
  while (xs[i]! < x) i++;
  const x0 = xs[i - 1]!;
  const x1 = xs[i]!;
  const t = x1 > x0 ? (x - x0) / (x1 - x0) : 0;
  return values[i - 1]! + t * (values[i]! - values[i - 1]!);
}

/** 0 at t <= 0, 1 at t >= 1, smooth (C1) between. */
export function smoothstep(t: number): number {
  if (t <= 0) return 0;
  if (t >= 1) return 1;
  return t * t * (3 - 2 * t);
}

/** Raised-cosine falloff (Xface's influence): 1 at distance 0, 0 at `radius` and beyond. */
export function raisedCosine(distance: number, radius: number): number {
  if (distance >= radius) return 0;
  return 0.5 * (1 + Math.cos((Math.PI * distance) / radius));
}

export function distance3(a: Vec3, b: Vec3): number {
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}
