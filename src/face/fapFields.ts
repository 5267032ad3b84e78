// Per-FAP displacement fields of the default head: for each FAP (and each direction where the two behave
// differently), the offset of every vertex at a reference FAP value, to be used as a relative morph target.
//
// Hand-tuned (not data-derived): each field is the FAP's MPEG-4 direction × FAPU0 × a weight that is 1 at the
// FAP's feature point. Along a contour, neighbouring FAPs share the contour through partitions of unity (hat
// functions between their feature points), so that equal values on, say, FAPs 4, 8, 9 and 12, 13 (with the
// corners' opposite sign convention) move the whole lip contour by the same distance. Upper- and lower-lip fields
// never reach across the lip line, and upper- and lower-lid fields never reach across the lid line.

import { CANONICAL_CONTOURS, FDP_LANDMARK } from './canonicalFaceData.ts';
import type { Fapu0 } from './fapu.ts';
import type { HeadLayout } from './headGeometry.ts';
import { ContourProfile, distance3, landmarkAt, raisedCosine, smoothstep, type Vec3 } from './landmarkGeometry.ts';
import { VERTEX_ROLES, type MeshBuilder, type VertexRole } from './meshBuilder.ts';
import { FAP_TABLE } from '../fap/fapTable.ts';

/**
 * Where the lip FAPs' fields come from: 'data' (experimental) regressed from tracked GRID s1 video
 * (scripts/face/derive-fap-fields.py) on the face's landmarks, inside the hand-tuned regions; 'hand' the
 * hand-tuned falloffs only (default). The skull, neck and mouth interior use the hand-tuned fields either way.
 */
export type FieldSource = 'data' | 'hand';

/** Per data-derived FAP: landmark → [dx, dy, dz] (cm per cm of the FAP's feature-point motion). */
export type DataFapFields = ReadonlyMap<number, ReadonlyMap<number, Vec3>>;

/**
 * Loads the data-derived lip fields (`fields: 'data'`): a separate module of about 140 KB, fetched only when
 * asked for, so the default face does not carry it.
 */
export async function loadDataFapFields(): Promise<DataFapFields> {
  const { DATA_FAP_FIELDS } = await import('./dataFapFields.ts');
  return new Map(
    Object.entries(DATA_FAP_FIELDS).map(([fap, flat]) => {
      const byLandmark = new Map<number, Vec3>();
      for (let i = 0; i < flat.length; i += 4) byLandmark.set(flat[i]!, [flat[i + 1]!, flat[i + 2]!, flat[i + 3]!]);
      return [Number(fap), byLandmark];
    }),
  );
}

/**
 * Replaces a hand-tuned lip field on the face's own landmarks by the data-derived one, inside the hand-tuned
 * field's region (so the upper-lip FAPs still never move the lower lip). On the FAP's own feature point the
 * field is exactly its MPEG-4 direction, as the standard defines it.
 */
function withDataField(spec: Spec, fapu: Fapu0, data: DataFapFields, featurePoints: ReadonlySet<number>): Spec {
  const field = data.get(spec.fap);
  if (!field) return spec;
  const amount = fapuOf(spec.fap, fapu);
  const own = FDP_LANDMARK[FAP_TABLE[spec.fap - 1]!.fdp];
  return {
    ...spec,
    field: (p, vertex) => {
      const hand = spec.field(p, vertex);
      if (vertex >= 468 || !hand) return hand;
      if (vertex === own) return scaled(fapDirection(spec.fap), amount);
      // Other FAPs' feature points are theirs: a field that moved them would change what those FAPs mean.
      if (featurePoints.has(vertex)) return null;
      const coefficient = field.get(vertex);
      return coefficient ? scaled(coefficient, amount) : null;
    },
  };
}

/** Which FAP values a target covers: all of them linearly, or only values above / below zero. */
export type TargetPolarity = 'both' | 'positive' | 'negative';

export interface FapMorphTarget {
  /** e.g. 'FAP19+' (positive values only), 'FAP4' (both directions). */
  readonly name: string;
  readonly fap: number;
  readonly polarity: TargetPolarity;
  /** FAP value at which the offsets below apply in full (1024 for translations: FAPU0). */
  readonly referenceValue: number;
  /** [vertices, 3] flattened, cm, relative to the neutral position. */
  readonly offsets: Float32Array;
}

/** FAP 47 (tongue roll, 1e-5 rad): the reference angle its field is baked at (0.5 rad). */
const TONGUE_ROLL_REFERENCE = 50_000;

const FACE_LIKE = new Set<VertexRole>([VERTEX_ROLES.face, VERTEX_ROLES.skull]);

type Field = (p: Vec3, vertex: number) => Vec3 | null;

interface Spec {
  fap: number;
  polarity: TargetPolarity;
  referenceValue?: number;
  field: Field;
}

/** Unit vector of a FAP's positive motion, in face axes (faps.tsv: +x = the face's left, +y up, +z forward). */
export function fapDirection(fap: number): Vec3 {
  const motion = FAP_TABLE[fap - 1]?.positiveMotion ?? 'na';
  if (motion.includes('(+x)')) return [1, 0, 0];
  if (motion.includes('(-x)')) return [-1, 0, 0];
  if (motion.includes('(+y)')) return [0, 1, 0];
  if (motion.includes('(-y)')) return [0, -1, 0];
  if (motion.includes('(+z)')) return [0, 0, 1];
  throw new Error(`FAP ${fap} is not a translation`);
}

function fapuOf(fap: number, fapu: Fapu0): number {
  const unit = FAP_TABLE[fap - 1]!.fapu;
  if (unit === 'AU' || unit === 'na') throw new Error(`FAP ${fap} is not measured in a length unit`);
  return fapu[`${unit}0` as keyof Fapu0];
}

function scaled(direction: Vec3, amount: number): Vec3 {
  return [direction[0] * amount, direction[1] * amount, direction[2] * amount];
}

/** Hat functions over `knots` (sorted x): weight of knot k at x, cosine-blended, a partition of unity inside. */
function hat(knots: readonly number[], k: number, x: number, extendEnds: boolean): number {
  const last = knots.length - 1;
  if (x < knots[0]!) return k === 0 && extendEnds ? 1 : 0;
  if (x > knots[last]!) return k === last && extendEnds ? 1 : 0;
  if (x === knots[last]!) return k === last ? 1 : 0;
  let i = 0;
  while (knots[i + 1]! < x) i++;
  const t = (x - knots[i]!) / (knots[i + 1]! - knots[i]!);
  const left = 0.5 * (1 + Math.cos(Math.PI * t));
  if (k === i) return left;
  if (k === i + 1) return 1 - left;
  return 0;
}

/** Everything the fields need to know about the neutral face. */
class FaceFrame {
  readonly innerUpper: ContourProfile;
  readonly innerLower: ContourProfile;
  readonly outerUpper: ContourProfile;
  readonly outerLower: ContourProfile;
  readonly upperRim = new Set<number>([...CANONICAL_CONTOURS.lipsInnerUpper, ...CANONICAL_CONTOURS.lipsOuterUpper]);
  readonly lowerRim = new Set<number>([...CANONICAL_CONTOURS.lipsInnerLower, ...CANONICAL_CONTOURS.lipsOuterLower]);
  /** Feature-point x of each lip contour's knots, from the face's right corner to its left. */
  readonly innerKnots: number[];
  readonly outerKnots: number[];
  readonly knots: { innerUpper: number[]; innerLower: number[]; outerUpper: number[]; outerLower: number[] };

  constructor(
    readonly landmarks: Float32Array,
    readonly builder: MeshBuilder,
  ) {
    this.innerUpper = new ContourProfile(landmarks, 'lipsInnerUpper');
    this.innerLower = new ContourProfile(landmarks, 'lipsInnerLower');
    this.outerUpper = new ContourProfile(landmarks, 'lipsOuterUpper');
    this.outerLower = new ContourProfile(landmarks, 'lipsOuterLower');
    const x = (point: string): number => this.fdp(point)[0];
    this.knots = {
      innerUpper: [x('2.5'), x('2.7'), x('2.2'), x('2.6'), x('2.4')],
      innerLower: [x('2.5'), x('2.9'), x('2.3'), x('2.8'), x('2.4')],
      outerUpper: [x('8.4'), x('8.6'), x('8.1'), x('8.5'), x('8.3')],
      outerLower: [x('8.4'), x('8.8'), x('8.2'), x('8.7'), x('8.3')],
    };
    this.innerKnots = this.knots.innerUpper;
    this.outerKnots = this.knots.outerUpper;
  }

  fdp(point: string): Vec3 {
    return landmarkAt(this.landmarks, FDP_LANDMARK[point]!);
  }

  /** +1 on the upper lip's side of the lip line, −1 on the lower's, for face-like vertices. */
  lipSide(p: Vec3, vertex: number): 1 | -1 {
    const corner = this.upperRim.has(vertex) && this.lowerRim.has(vertex);
    if (!corner && this.upperRim.has(vertex)) return 1;
    if (!corner && this.lowerRim.has(vertex)) return -1;
    const mid = (this.innerUpper.yAt(p[0]) + this.innerLower.yAt(p[0])) / 2;
    return p[1] >= mid ? 1 : -1;
  }

  /**
   * Depth into the lip from its inner contour, as a fraction of the lip's height (0 at the inner contour, 1 at
   * the outer), and the distance beyond the outer contour in cm.
   */
  lipDepth(p: Vec3, side: 1 | -1): { fraction: number; beyond: number } {
    const inner = side > 0 ? this.innerUpper.yAt(p[0]) : this.innerLower.yAt(p[0]);
    const outer = side > 0 ? this.outerUpper.yAt(p[0]) : this.outerLower.yAt(p[0]);
    const height = Math.max(0.15, Math.abs(outer - inner));
    const depth = side * (p[1] - inner);
    return { fraction: Math.max(0, depth / height), beyond: Math.max(0, depth - height) };
  }

  /** 1 inside the lips (between the outer contours), falling to 0 over 0.3 cm outside them. */
  lipBody(p: Vec3): number {
    if (p[0] < this.outerUpper.minX - 0.3 || p[0] > this.outerUpper.maxX + 0.3) return 0;
    const above = p[1] - this.outerUpper.yAt(p[0]);
    const below = this.outerLower.yAt(p[0]) - p[1];
    return raisedCosine(Math.max(0, above, below), 0.3);
  }
}

/** Vertical falloff beyond the outer lip contour, cm: the philtrum above, the chin's skin below. */
const LIP_SKIN_FALLOFF_CM = { upper: 1.1, lower: 1.4 };
/** Lateral falloff of the corner FAPs into the cheek beyond the corner, cm. */
const CORNER_CHEEK_FALLOFF_CM = 2.4;

function lipSpecs(frame: FaceFrame, fapu: Fapu0): Spec[] {
  // Knot order along x (the face's right to its left) and the FAP at each knot, per contour.
  const contours: { faps: number[]; upper: boolean; inner: boolean }[] = [
    { faps: [13, 9, 4, 8, 12], upper: true, inner: true },
    { faps: [13, 11, 5, 10, 12], upper: false, inner: true },
    { faps: [60, 56, 51, 55, 59], upper: true, inner: false },
    { faps: [60, 58, 52, 57, 59], upper: false, inner: false },
  ];
  const verticalWeight = (p: Vec3, vertex: number, upper: boolean | null, inner: boolean): number => {
    const side = frame.lipSide(p, vertex);
    if (upper !== null && side > 0 !== upper) return 0;
    const { fraction, beyond } = frame.lipDepth(p, side);
    if (inner) return 1 - smoothstep(fraction);
    if (fraction < 1) return smoothstep(fraction);
    return raisedCosine(beyond, side > 0 ? LIP_SKIN_FALLOFF_CM.upper : LIP_SKIN_FALLOFF_CM.lower);
  };
  // At the corners the lip's height vanishes, so the corner FAPs also reach out radially from their corner
  // point: exactly 1 on it, whichever lip the depth measure would assign it to.
  const innerCorners = [frame.fdp('2.4'), frame.fdp('2.5')];
  const outerCorners = [frame.fdp('8.3'), frame.fdp('8.4')];
  const cornerWeight = (p: Vec3, vertex: number, inner: boolean): number => {
    const corners = inner ? innerCorners : outerCorners;
    const nearest = Math.min(distance3(p, corners[0]!), distance3(p, corners[1]!));
    return Math.max(verticalWeight(p, vertex, null, inner), raisedCosine(nearest, inner ? 0.3 : 1.2));
  };
  const specs: Spec[] = [];
  const seen = new Set<number>();
  for (const contour of contours) {
    const knots = frame.knots[`${contour.inner ? 'inner' : 'outer'}${contour.upper ? 'Upper' : 'Lower'}`];
    contour.faps.forEach((fap, k) => {
      const isCorner = k === 0 || k === contour.faps.length - 1;
      if (isCorner && seen.has(fap)) return; // a corner FAP moves both lips: built once, from the upper contour
      seen.add(fap);
      const amount = fapuOf(fap, fapu);
      const direction = fapDirection(fap);
      specs.push({
        fap,
        polarity: 'both',
        field: (p, vertex) => {
          const across = hat(knots, k, p[0], isCorner);
          if (across === 0) return null;
          const lateral = isCorner
            ? raisedCosine(Math.max(0, Math.abs(p[0]) - Math.abs(knots[k]!)), CORNER_CHEEK_FALLOFF_CM)
            : 1;
          const vertical = isCorner
            ? cornerWeight(p, vertex, contour.inner)
            : verticalWeight(p, vertex, contour.upper, contour.inner);
          const weight = across * lateral * vertical;
          return weight > 0 ? scaled(direction, amount * weight) : null;
        },
      });
    });
  }
  // Corner stretch (6, 7 inner; 53, 54 outer): the corner moves sideways, the lip between follows in proportion.
  for (const [fap, inner, cornerKnot] of [
    [6, true, 4],
    [7, true, 0],
    [53, false, 4],
    [54, false, 0],
  ] as const) {
    const knots = inner ? frame.innerKnots : frame.outerKnots;
    const cornerX = knots[cornerKnot]!;
    const amount = fapuOf(fap, fapu);
    const direction = fapDirection(fap);
    specs.push({
      fap,
      polarity: 'both',
      field: (p, vertex) => {
        const along = p[0] / cornerX; // 1 at this corner, 0 at the midline, negative on the other side
        if (along <= 0) return null;
        const lateral = raisedCosine(Math.max(0, Math.abs(p[0]) - Math.abs(cornerX)), CORNER_CHEEK_FALLOFF_CM);
        const weight = smoothstep(Math.min(1, along)) * lateral * cornerWeight(p, vertex, inner);
        return weight > 0 ? scaled(direction, amount * weight) : null;
      },
    });
  }
  // Lip protrusion (16 lower, 17 upper): the whole lip body, strongest at the middle.
  for (const [fap, upper] of [
    [16, false],
    [17, true],
  ] as const) {
    const amount = fapuOf(fap, fapu);
    const halfWidth = frame.outerKnots[4]!;
    specs.push({
      fap,
      polarity: 'both',
      field: (p, vertex) => {
        if (frame.lipSide(p, vertex) > 0 !== upper) return null;
        const across = Math.max(0, Math.cos((Math.PI / 2) * Math.min(1, Math.abs(p[0]) / halfWidth)));
        const { beyond } = frame.lipDepth(p, upper ? 1 : -1);
        const weight = across * raisedCosine(beyond, 0.8);
        return weight > 0 ? [0, 0, amount * weight] : null;
      },
    });
  }
  // Chin boss (18): raises and compresses the chin below the lower lip.
  const chinBoss = frame.fdp('2.10');
  specs.push({
    fap: 18,
    polarity: 'both',
    field: (p, vertex) => {
      if (frame.lipSide(p, vertex) > 0) return null;
      const weight = raisedCosine(distance3(p, chinBoss), 2.0) * (1 - frame.lipBody(p));
      return weight > 0 ? [0, fapu.MNS0 * weight, 0] : null;
    },
  });
  return specs;
}

/** How far above the upper lid contour / below the lower one the lid's skin moves, cm. */
const LID_FALLOFF_CM = { upper: 0.95, lower: 0.65 };

function lidSpecs(frame: FaceFrame): Spec[] {
  const specs: Spec[] = [];
  for (const side of ['left', 'right'] as const) {
    const upper = new ContourProfile(frame.landmarks, side === 'left' ? 'leftEyeUpper' : 'rightEyeUpper');
    const lower = new ContourProfile(frame.landmarks, side === 'left' ? 'leftEyeLower' : 'rightEyeLower');
    const upperRim = new Set<number>(CANONICAL_CONTOURS[side === 'left' ? 'leftEyeUpper' : 'rightEyeUpper']);
    const lowerRim = new Set<number>(CANONICAL_CONTOURS[side === 'left' ? 'leftEyeLower' : 'rightEyeLower']);
    const lidSide = (p: Vec3, vertex: number): 1 | -1 | 0 => {
      if (p[0] <= upper.minX || p[0] >= upper.maxX) return 0;
      const corner = upperRim.has(vertex) && lowerRim.has(vertex);
      if (corner) return 0;
      if (upperRim.has(vertex)) return 1;
      if (lowerRim.has(vertex)) return -1;
      return p[1] >= (upper.yAt(p[0]) + lower.yAt(p[0])) / 2 ? 1 : -1;
    };
    const gap = (x: number): Vec3 => [0, upper.yAt(x) - lower.yAt(x), upper.zAt(x) - lower.zAt(x)];
    const upperWeight = (p: Vec3, vertex: number): number =>
      lidSide(p, vertex) === 1 ? raisedCosine(Math.max(0, p[1] - upper.yAt(p[0])), LID_FALLOFF_CM.upper) : 0;
    const lowerWeight = (p: Vec3, vertex: number): number =>
      lidSide(p, vertex) === -1 ? raisedCosine(Math.max(0, lower.yAt(p[0]) - p[1]), LID_FALLOFF_CM.lower) : 0;
    const [upperFap, lowerFap] = side === 'left' ? [19, 21] : [20, 22];
    // Closing (+): each lid point travels to the opposite lid's neutral contour, so 19 + 21 = 1024 shuts the
    // eye exactly. Opening (−): straight up (upper) or down (lower), by the same distance per 1024.
    specs.push(
      {
        fap: upperFap,
        polarity: 'positive',
        field: (p, v) => nonZero(scaled(gap(p[0]), -upperWeight(p, v))),
      },
      {
        fap: upperFap,
        polarity: 'negative',
        field: (p, v) => nonZero([0, gap(p[0])[1] * upperWeight(p, v), 0]),
      },
      {
        fap: lowerFap,
        polarity: 'positive',
        field: (p, v) => nonZero(scaled(gap(p[0]), lowerWeight(p, v))),
      },
      {
        fap: lowerFap,
        polarity: 'negative',
        field: (p, v) => nonZero([0, -gap(p[0])[1] * lowerWeight(p, v), 0]),
      },
    );
  }
  return specs;
}

function nonZero(offset: Vec3): Vec3 | null {
  return offset[0] === 0 && offset[1] === 0 && offset[2] === 0 ? null : offset;
}

function browSpecs(frame: FaceFrame, fapu: Fapu0): Spec[] {
  const specs: Spec[] = [];
  for (const side of ['left', 'right'] as const) {
    const sign = side === 'left' ? 1 : -1;
    const browUpper = new ContourProfile(frame.landmarks, side === 'left' ? 'leftBrowUpper' : 'rightBrowUpper');
    const browLower = new ContourProfile(frame.landmarks, side === 'left' ? 'leftBrowLower' : 'rightBrowLower');
    const lid = new ContourProfile(frame.landmarks, side === 'left' ? 'leftEyeUpper' : 'rightEyeUpper');
    const points = side === 'left' ? ['4.1', '4.3', '4.5'] : ['4.2', '4.4', '4.6'];
    // Knots from the midline outwards (u = distance from the midline on this side): inner, middle, outer.
    const knots = points.map((point) => Math.abs(frame.fdp(point)[0]));
    const raiseFaps = side === 'left' ? [31, 33, 35] : [32, 34, 36];
    // 1 on the brow (between its contours), fading up the forehead and down to 0 at the upper lid's contour.
    const vertical = (p: Vec3): number => {
      const top = browUpper.yAt(p[0]);
      const bottom = browLower.yAt(p[0]);
      if (p[1] >= top) return raisedCosine(p[1] - top, 3.6);
      if (p[1] >= bottom) return 1;
      const toLid = Math.max(0.2, bottom - lid.yAt(p[0]));
      return raisedCosine(bottom - p[1], toLid);
    };
    // Inner, middle and outer brow FAPs share the brow; the inner one fades out across the midline, where the
    // other side's takes over (0.5 each at the midline), the outer one into the temple.
    const across = (p: Vec3, k: number): number => {
      const u = sign * p[0];
      const [inner, , outer] = knots as [number, number, number];
      if (u < inner) return k === 0 ? smoothstep((u + inner) / (2 * inner)) : 0;
      if (u > outer) return k === 2 ? raisedCosine(u - outer, 2.2) : 0;
      return hat(knots, k, u, false);
    };
    raiseFaps.forEach((fap, k) => {
      specs.push({
        fap,
        polarity: 'both',
        field: (p) => {
          if (p[1] < lid.yAt(p[0]) - 0.1) return null;
          const weight = across(p, k) * vertical(p);
          return weight > 0 ? [0, fapu.ENS0 * weight, 0] : null;
        },
      });
    });
    const squeezeFap = side === 'left' ? 37 : 38;
    const squeezeDirection = fapDirection(squeezeFap);
    specs.push({
      fap: squeezeFap,
      polarity: 'both',
      field: (p) => {
        if (p[1] < lid.yAt(p[0]) - 0.1) return null;
        const weight = (across(p, 0) + 0.5 * across(p, 1)) * vertical(p);
        return weight > 0 ? scaled(squeezeDirection, fapu.ES0 * weight) : null;
      },
    });
  }
  return specs;
}

function cheekAndNoseSpecs(frame: FaceFrame, fapu: Fapu0): Spec[] {
  const specs: Spec[] = [];
  const eyeLower = {
    left: new ContourProfile(frame.landmarks, 'leftEyeLower'),
    right: new ContourProfile(frame.landmarks, 'rightEyeLower'),
  };
  const radial = (fap: number, point: string, radius: number, exclude?: (p: Vec3) => boolean): Spec => {
    const centre = frame.fdp(point);
    const direction = fapDirection(fap);
    const amount = fapuOf(fap, fapu);
    return {
      fap,
      polarity: fap === 41 || fap === 42 ? 'positive' : 'both',
      field: (p) => {
        if (exclude?.(p)) return null;
        const weight = raisedCosine(distance3(p, centre), radius) * (1 - frame.lipBody(p));
        return weight > 0 ? scaled(direction, amount * weight) : null;
      },
    };
  };
  // The cheeks stop 0.3 cm below the lower lid: the lids move only by their own FAPs (19-22), which keeps the
  // lid pair rule (19 + 21 <= 1024) sufficient to stop them crossing.
  const aboveLowerLid = (side: 'left' | 'right') => (p: Vec3) => {
    const profile = eyeLower[side];
    return p[0] > profile.minX - 0.3 && p[0] < profile.maxX + 0.3 && p[1] > profile.yAt(p[0]) - 0.3;
  };
  specs.push(
    radial(39, '5.1', 3.0, aboveLowerLid('left')),
    radial(40, '5.2', 3.0, aboveLowerLid('right')),
    radial(41, '5.3', 2.4, aboveLowerLid('left')),
    radial(42, '5.4', 2.4, aboveLowerLid('right')),
    radial(61, '9.1', 1.2),
    radial(62, '9.2', 1.2),
    radial(63, '9.3', 1.8),
    radial(64, '9.3', 2.0),
  );
  return specs;
}

function tongueSpecs(layout: HeadLayout, fapu: Fapu0): Spec[] {
  const along = (p: Vec3): number => (p[2] - layout.tongueBackZ) / (layout.tongueTipZ - layout.tongueBackZ);
  const tip = (p: Vec3): number => smoothstep((along(p) - 0.35) / 0.65);
  const body = (p: Vec3): number => raisedCosine(Math.abs(along(p) - 0.5), 0.55);
  return [
    { fap: 43, polarity: 'both', field: (p) => nonZero([-fapu.MW0 * tip(p), 0, 0]) },
    { fap: 44, polarity: 'both', field: (p) => nonZero([0, fapu.MNS0 * tip(p), 0]) },
    { fap: 45, polarity: 'both', field: (p) => nonZero([0, 0, fapu.MW0 * tip(p)]) },
    { fap: 46, polarity: 'both', field: (p) => nonZero([0, fapu.MNS0 * body(p), 0]) },
    {
      fap: 47,
      polarity: 'positive',
      referenceValue: TONGUE_ROLL_REFERENCE,
      // Sides curl up: a rotation of each half about the midline, linearised at the reference angle.
      field: (p) => nonZero([0, Math.abs(p[0]) * Math.tan(TONGUE_ROLL_REFERENCE * 1e-5) * body(p), 0]),
    },
  ];
}

/** Builds every FAP morph target of the head. */
export function buildFapMorphTargets(
  builder: MeshBuilder,
  landmarks: Float32Array,
  layout: HeadLayout,
  fapu: Fapu0,
  dataFields: DataFapFields | null = null,
): FapMorphTarget[] {
  const frame = new FaceFrame(landmarks, builder);
  const lipFeaturePoints = new Set<number>();
  for (const fap of dataFields?.keys() ?? []) {
    const landmark = FDP_LANDMARK[FAP_TABLE[fap - 1]!.fdp];
    if (landmark !== undefined) lipFeaturePoints.add(landmark);
  }
  const lips = lipSpecs(frame, fapu).map((spec) =>
    dataFields ? withDataField(spec, fapu, dataFields, lipFeaturePoints) : spec,
  );
  const faceSpecs = [...lips, ...lidSpecs(frame), ...browSpecs(frame, fapu), ...cheekAndNoseSpecs(frame, fapu)];
  const targets: FapMorphTarget[] = [];
  const count = builder.vertexCount;
  const bake = (spec: Spec, roles: Set<VertexRole>): void => {
    const offsets = new Float32Array(count * 3);
    let moved = false;
    for (let v = 0; v < count; v++) {
      const source = builder.fieldSources[v]!;
      if (!roles.has(builder.roles[source]!)) continue;
      const offset = spec.field(builder.position(source), source);
      if (!offset) continue;
      const scale = builder.fieldScales[v]!;
      offsets[3 * v] = offset[0] * scale;
      offsets[3 * v + 1] = offset[1] * scale;
      offsets[3 * v + 2] = offset[2] * scale;
      moved = true;
    }
    if (!moved) throw new Error(`the field of FAP ${spec.fap} moves no vertex`);
    const suffix = spec.polarity === 'positive' ? '+' : spec.polarity === 'negative' ? '-' : '';
    targets.push({
      name: `FAP${spec.fap}${suffix}`,
      fap: spec.fap,
      polarity: spec.polarity,
      referenceValue: spec.referenceValue ?? (spec.polarity === 'negative' ? -1024 : 1024),
      offsets,
    });
  };
  for (const spec of faceSpecs) bake(spec, FACE_LIKE);
  for (const spec of tongueSpecs(layout, fapu)) bake(spec, new Set([VERTEX_ROLES.tongue]));
  return targets;
}
