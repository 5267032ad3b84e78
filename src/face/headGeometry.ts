// Builds the default head around the neutral MediaPipe face: the opened face mask, a skull closed behind its
// silhouette, hair, brows and lashes, the lips' inner surface, the mouth cavity, teeth and tongue, the lids'
// thickness, and a neck with shoulders. All lengths in cm, +x = the face's left, +y up, +z forward.

import { CANONICAL_CONTOURS, CANONICAL_TRIANGLES } from './canonicalFaceData.ts';
import { ContourProfile, landmarkAt, smoothstep, type Vec3 } from './landmarkGeometry.ts';
import { MATERIAL_SLOTS, MeshBuilder, VERTEX_ROLES, awayFrom, towards } from './meshBuilder.ts';

/** The face's outer silhouette (MediaPipe FACE_OVAL), a closed loop. */
export const FACE_OVAL = [
  10, 338, 297, 332, 284, 251, 389, 356, 454, 323, 361, 288, 397, 365, 379, 378, 400, 377, 152, 148, 176, 149, 150, 136,
  172, 58, 132, 93, 234, 127, 162, 21, 54, 103, 67, 109,
] as const;

/** Where the head's parts sit, cm; computed from the neutral landmarks. */
export interface HeadLayout {
  /** Ellipsoid that the skull follows: centre and radii. */
  skullCentre: Vec3;
  skullRadii: Vec3;
  /** Jaw rotation pivot (between the jaw joints). */
  jawPivot: Vec3;
  /** MPEG-4 FDP 7.1, top of the spine: the centre of head rotation (FAPs 48-50). */
  spineTop: Vec3;
  /** Base of the neck (the skeleton's root). */
  neckBase: Vec3;
  /** Mouth centre at the lip line, just behind the lips. */
  mouthCentre: Vec3;
  eyeCentreLeft: Vec3;
  eyeCentreRight: Vec3;
  eyeRadius: number;
  irisRadius: number;
  /** Tongue: back and tip along z, for the tongue FAP fields. */
  tongueBackZ: number;
  tongueTipZ: number;
}

const SKIN: readonly [number, number, number] = [1, 1, 1];
/** Vertex colours multiply the material colour: lips redder, lid rims pinker. */
const LIP_TINT: readonly [number, number, number] = [0.78, 0.52, 0.52];
const RIM_TINT: readonly [number, number, number] = [0.9, 0.7, 0.68];

export function buildHead(landmarks: Float32Array): { builder: MeshBuilder; layout: HeadLayout } {
  const builder = new MeshBuilder();
  const layout = planLayout(landmarks);
  addFaceMask(builder, landmarks);
  const skullRings = addSkull(builder, landmarks, layout);
  addHair(builder, skullRings, layout);
  addBrows(builder, landmarks);
  addLashes(builder, landmarks);
  addLipsAndMouth(builder, landmarks, layout);
  addEyeRims(builder, landmarks, layout);
  addTeeth(builder, layout);
  addTongue(builder, layout);
  addEars(builder, layout);
  addNeckAndShoulders(builder, layout);
  return { builder, layout };
}

function planLayout(landmarks: Float32Array): HeadLayout {
  const lip = landmarkAt(landmarks, 13);
  const chin = landmarkAt(landmarks, 152);
  const eyeRadius = 1.2;
  const eyeCentre = (side: 'left' | 'right'): Vec3 => {
    const pupil = landmarkAt(landmarks, side === 'left' ? 473 : 468);
    const contour = [
      ...CANONICAL_CONTOURS[side === 'left' ? 'leftEyeUpper' : 'rightEyeUpper'],
      ...CANONICAL_CONTOURS[side === 'left' ? 'leftEyeLower' : 'rightEyeLower'],
    ];
    // The deepest centre that keeps the eyeball 0.04 cm behind every lid-contour point.
    let centreZ = pupil[2] - eyeRadius;
    for (const index of contour) {
      const q = landmarkAt(landmarks, index);
      const planar = (q[0] - pupil[0]) ** 2 + (q[1] - pupil[1]) ** 2;
      const clearance = (eyeRadius + 0.04) ** 2 - planar;
      if (clearance > 0) centreZ = Math.min(centreZ, q[2] - Math.sqrt(clearance));
    }
    return [pupil[0], pupil[1], centreZ];
  };
  return {
    skullCentre: [0, 1.6, -3.2],
    skullRadii: [7.9, 10.6, 9.4],
    jawPivot: [0, -0.8, -3.0],
    spineTop: [0, -5.5, -4.5],
    neckBase: [0, -17, -5.5],
    mouthCentre: [0, lip[1], lip[2] - 1.2],
    eyeCentreLeft: eyeCentre('left'),
    eyeCentreRight: eyeCentre('right'),
    eyeRadius,
    irisRadius: 0.56,
    tongueBackZ: chin[2] - 5.2,
    tongueTipZ: lip[2] - 1.0,
  };
}

function lipLandmarks(landmarks: Float32Array): Set<number> {
  // Landmarks between the outer and inner lip contours (inclusive) get the lip tint.
  const outerUpper = new ContourProfile(landmarks, 'lipsOuterUpper');
  const outerLower = new ContourProfile(landmarks, 'lipsOuterLower');
  const lips = new Set<number>();
  for (let i = 0; i < 468; i++) {
    const [x, y] = landmarkAt(landmarks, i);
    if (x < outerUpper.minX - 0.01 || x > outerUpper.maxX + 0.01) continue;
    if (y <= outerUpper.yAt(x) + 0.01 && y >= outerLower.yAt(x) - 0.01) lips.add(i);
  }
  return lips;
}

function addFaceMask(builder: MeshBuilder, landmarks: Float32Array): void {
  const lips = lipLandmarks(landmarks);
  for (let i = 0; i < 468; i++) {
    const [x, y, z] = landmarkAt(landmarks, i);
    builder.addVertex(x, y, z, VERTEX_ROLES.face, { color: lips.has(i) ? LIP_TINT : SKIN });
  }
  for (let t = 0; t < CANONICAL_TRIANGLES.length; t += 3) {
    const a = CANONICAL_TRIANGLES[t]!;
    const b = CANONICAL_TRIANGLES[t + 1]!;
    const c = CANONICAL_TRIANGLES[t + 2]!;
    const slot = lips.has(a) && lips.has(b) && lips.has(c) ? MATERIAL_SLOTS.lips : MATERIAL_SLOTS.skin;
    builder.addTriangle(slot, a, b, c);
  }
}

/** Point on the skull ellipsoid at polar angle `phi` from the back pole and azimuth `theta`, scaled by `radius`. */
function skullPoint(layout: HeadLayout, phi: number, theta: number, radius: number): Vec3 {
  const [cx, cy, cz] = layout.skullCentre;
  const [a, b, c] = layout.skullRadii;
  let y = b * radius * Math.sin(phi) * Math.sin(theta);
  const z = -c * radius * Math.cos(phi);
  // Flatten the lower back into a nape, so the skull does not hang below the ears behind the neck.
  if (y < 0) y *= 1 - 0.45 * smoothstep(-z / c);
  return [cx + a * radius * Math.sin(phi) * Math.cos(theta), cy + y, cz + z];
}

/** Closes the head behind the face's silhouette with rings that converge on the back of the skull. */
function addSkull(builder: MeshBuilder, landmarks: Float32Array, layout: HeadLayout): number[][] {
  const ringCount = 10;
  const [cx, cy, cz] = layout.skullCentre;
  const [a, b, c] = layout.skullRadii;
  const rings: number[][] = [FACE_OVAL.slice()];
  const starts = FACE_OVAL.map((index) => {
    const [x, y, z] = landmarkAt(landmarks, index);
    const u: Vec3 = [(x - cx) / a, (y - cy) / b, (z - cz) / c];
    const radius = Math.hypot(u[0], u[1], u[2]);
    return { phi: Math.acos(-u[2] / radius), theta: Math.atan2(u[1], u[0]), radius };
  });
  for (let k = 1; k < ringCount; k++) {
    const t = k / ringCount;
    const ring = starts.map(({ phi, theta, radius }) => {
      const blend = smoothstep(Math.min(1, t * 2.5));
      const point = skullPoint(layout, phi * (1 - t), theta, radius + (1 - radius) * blend);
      return builder.addVertex(point[0], point[1], point[2], VERTEX_ROLES.skull);
    });
    rings.push(ring);
  }
  const outward = awayFrom(layout.skullCentre);
  for (let k = 0; k + 1 < rings.length; k++)
    builder.bridgeRings(MATERIAL_SLOTS.skin, rings[k]!, rings[k + 1]!, true, outward);
  const pole = skullPoint(layout, 0, 0, 1);
  const poleIndex = builder.addVertex(pole[0], pole[1], pole[2], VERTEX_ROLES.skull);
  builder.capRing(MATERIAL_SLOTS.skin, rings[rings.length - 1]!, poleIndex, true, outward);
  rings.push([poleIndex]);
  return rings;
}

/** Hair: a shell 0.45 cm outside the skull, above a hairline that rises from the nape to the forehead. */
function addHair(builder: MeshBuilder, skullRings: number[][], layout: HeadLayout): void {
  const [cx, cy, cz] = layout.skullCentre;
  // Hairline height (cm) by depth: the forehead in front, sideburns down to the ears, the nape behind.
  const hairline = (z: number): number => -5.5 + 12 * smoothstep((z - cz + 6) / 14);
  const shell = skullRings.map((ring) =>
    ring.map((index) => {
      const [x, y, z] = builder.position(index);
      const direction: Vec3 = [x - cx, y - cy, z - cz];
      const length = Math.hypot(...direction);
      const offset = 0.45 * (y > hairline(z) ? 1 : 0.2);
      return builder.addVertex(
        x + (direction[0] / length) * offset,
        y + (direction[1] / length) * offset,
        z + (direction[2] / length) * offset,
        VERTEX_ROLES.hair,
        { fieldSource: index },
      );
    }),
  );
  const isHair = (index: number): boolean => {
    const [, y, z] = builder.position(index);
    return y > hairline(z);
  };
  const outward = awayFrom(layout.skullCentre);
  for (let k = 0; k + 1 < shell.length; k++) {
    const from = shell[k]!;
    const to = shell[k + 1]!;
    for (let i = 0; i < from.length; i++) {
      const j = (i + 1) % from.length;
      if (to.length === 1) {
        if ([from[i]!, from[j]!, to[0]!].every(isHair)) {
          builder.addFacingTriangle(MATERIAL_SLOTS.hair, from[i]!, from[j]!, to[0]!, outward);
        }
        continue;
      }
      if (![from[i]!, to[i]!, to[j]!, from[j]!].every(isHair)) continue;
      builder.addFacingTriangle(MATERIAL_SLOTS.hair, from[i]!, to[i]!, to[j]!, outward);
      builder.addFacingTriangle(MATERIAL_SLOTS.hair, from[i]!, to[j]!, from[j]!, outward);
    }
  }
}

/** Eyebrows: a strip between each brow's upper and lower contour, lifted 0.06 cm off the skin. */
function addBrows(builder: MeshBuilder, landmarks: Float32Array): void {
  const strips: [readonly number[], readonly number[]][] = [
    [CANONICAL_CONTOURS.rightBrowUpper, CANONICAL_CONTOURS.rightBrowLower],
    [CANONICAL_CONTOURS.leftBrowUpper, CANONICAL_CONTOURS.leftBrowLower],
  ];
  for (const [upper, lower] of strips) {
    const lift = (index: number): number => {
      const [x, y, z] = landmarkAt(landmarks, index);
      return builder.addVertex(x, y, z + 0.08, VERTEX_ROLES.face, { fieldSource: index });
    };
    const top = upper.map(lift);
    const bottom = lower.map(lift);
    // Both contours run from the midline outwards on the left and from outside inwards on the right: the
    // quads face +z either way once ordered by x.
    const order = (ring: number[]): number[] =>
      [...ring].sort((i, j) => builder.position(i)[0] - builder.position(j)[0]);
    builder.bridgeRings(MATERIAL_SLOTS.hair, order(bottom), order(top), false, () => [0, 0.3, 1]);
  }
}

/** Upper lashes: a thin dark fringe along each upper lid contour, angled forwards and up. */
function addLashes(builder: MeshBuilder, landmarks: Float32Array): void {
  for (const contour of [CANONICAL_CONTOURS.rightEyeUpper, CANONICAL_CONTOURS.leftEyeUpper]) {
    const ordered = [...contour].sort((i, j) => landmarkAt(landmarks, i)[0] - landmarkAt(landmarks, j)[0]);
    const base = ordered.map((index) => {
      const [x, y, z] = landmarkAt(landmarks, index);
      return builder.addVertex(x, y, z + 0.02, VERTEX_ROLES.eyeRim, { fieldSource: index });
    });
    const tip = ordered.map((index, i) => {
      const [x, y, z] = landmarkAt(landmarks, index);
      const along = i / (ordered.length - 1);
      const length = 0.12 + 0.1 * Math.sin(Math.PI * along);
      return builder.addVertex(x, y + length * 0.6, z + length, VERTEX_ROLES.eyeRim, { fieldSource: index });
    });
    builder.bridgeRings(MATERIAL_SLOTS.hair, base, tip, false, () => [0, -1, 0.6]);
  }
}

/** The lips' inner surface rolling into the mouth, and the cavity behind it. */
function addLipsAndMouth(builder: MeshBuilder, landmarks: Float32Array, layout: HeadLayout): void {
  const upper = CANONICAL_CONTOURS.lipsInnerUpper;
  const lower = CANONICAL_CONTOURS.lipsInnerLower;
  // One loop: right corner, along the upper lip to the left corner, back along the lower lip.
  const rim = [...upper, ...lower.slice(1, -1).reverse()];
  const isLower = rim.map((_, i) => i > upper.length - 1);
  const [mx, my, mz] = layout.mouthCentre;
  const roll = rim.map((index, i) => {
    const [x, y, z] = landmarkAt(landmarks, index);
    const vertical = isLower[i] ? -0.18 : 0.18;
    const corner = index === upper[0] || index === upper[upper.length - 1];
    return builder.addVertex(x * 0.97, y + (corner ? 0 : vertical), z - 0.4, VERTEX_ROLES.lipRoll, {
      fieldSource: index,
      color: LIP_TINT,
    });
  });
  builder.bridgeRings(MATERIAL_SLOTS.lips, rim, roll, true, (p) => [0, my - p[1], 0.2]);
  // Cavity rings: from the lips' roll to an ellipsoidal pocket that closes at the throat.
  const depths = [0.35, 1.2, 2.4, 3.6, 4.4];
  const radii: [number, number][] = [
    [0.85, 0.35],
    [1.0, 0.8],
    [1.0, 1.0],
    [0.85, 0.9],
    [0.5, 0.55],
  ];
  let previous = roll;
  depths.forEach((depth, k) => {
    const [sx, sy] = radii[k]!;
    const ring = rim.map((index, i) => {
      const [x, y] = landmarkAt(landmarks, index);
      const angle = Math.atan2(y - my + (isLower[i] ? -0.2 : 0.2), x - mx);
      const role = Math.sin(angle) < 0 ? VERTEX_ROLES.mouthLower : VERTEX_ROLES.mouthUpper;
      const rx = 2.4 * sx;
      const ry = (Math.sin(angle) < 0 ? 1.9 : 1.6) * sy;
      return builder.addVertex(
        mx + rx * Math.cos(angle),
        my + ry * Math.sin(angle),
        mz + 0.6 - depth - 0.4 * Math.abs(Math.cos(angle)),
        role,
        // The first two rings follow their lip point (fully, then half), so the cavity stays behind the lips
        // when the corners move in or out.
        k < 2 ? { fieldSource: index, fieldScale: k === 0 ? 1 : 0.5 } : {},
      );
    });
    builder.bridgeRings(MATERIAL_SLOTS.mouth, previous, ring, true, towards(layout.mouthCentre));
    previous = ring;
  });
  const back = builder.addVertex(mx, my - 0.2, mz - 4.2, VERTEX_ROLES.mouthLower);
  builder.capRing(MATERIAL_SLOTS.mouth, previous, back, true, () => [0, 0, 1]);
}

/** The lids' thickness: each eye contour continues 0.35 cm backwards behind the eyeball's silhouette. */
function addEyeRims(builder: MeshBuilder, landmarks: Float32Array, layout: HeadLayout): void {
  const eyes: [readonly number[], readonly number[], Vec3][] = [
    [CANONICAL_CONTOURS.leftEyeUpper, CANONICAL_CONTOURS.leftEyeLower, layout.eyeCentreLeft],
    [CANONICAL_CONTOURS.rightEyeUpper, CANONICAL_CONTOURS.rightEyeLower, layout.eyeCentreRight],
  ];
  for (const [upper, lower, centre] of eyes) {
    const sortedUpper = [...upper].sort((i, j) => landmarkAt(landmarks, i)[0] - landmarkAt(landmarks, j)[0]);
    const sortedLower = [...lower].sort((i, j) => landmarkAt(landmarks, i)[0] - landmarkAt(landmarks, j)[0]);
    const rim = [...sortedUpper, ...sortedLower.slice(1, -1).reverse()];
    let previous = rim;
    for (const [back, spread] of [
      [0.18, 1.02],
      [0.55, 1.12],
    ] as const) {
      const ring = rim.map((index) => {
        const [x, y, z] = landmarkAt(landmarks, index);
        return builder.addVertex(
          centre[0] + (x - centre[0]) * spread,
          centre[1] + (y - centre[1]) * spread,
          z - back,
          VERTEX_ROLES.eyeRim,
          { fieldSource: index, color: RIM_TINT },
        );
      });
      builder.bridgeRings(MATERIAL_SLOTS.skin, previous, ring, true, towards(centre));
      previous = ring;
    }
  }
}

/** A row of teeth: a curved band along a horseshoe arch, with a scalloped biting edge. */
function addToothRow(
  builder: MeshBuilder,
  options: { front: number; halfWidth: number; depth: number; top: number; bottom: number; upper: boolean },
): void {
  const role = options.upper ? VERTEX_ROLES.mouthUpper : VERTEX_ROLES.mouthLower;
  const segments = 28;
  const thickness = 0.28;
  const rows: number[][] = [[], [], [], []]; // front-top, front-bottom, back-bottom, back-top
  for (let s = 0; s <= segments; s++) {
    const angle = (s / segments - 0.5) * 2.3; // radians around the arch
    const along = Math.abs(s / segments - 0.5) * 2; // 0 at the incisors, 1 at the molars
    const toothPhase = Math.abs(Math.sin((s / segments) * Math.PI * 7));
    const edgeDip = 0.05 * (1 - toothPhase) + 0.12 * along;
    const x = options.halfWidth * Math.sin(angle);
    const z = options.front - options.depth * (1 - Math.cos(angle));
    const inward = [-Math.sin(angle), 0, -Math.cos(angle)] as const;
    const edge = options.upper ? options.bottom + edgeDip : options.top - edgeDip;
    const root = options.upper ? options.top : options.bottom;
    const colour = [1 - 0.12 * (1 - toothPhase), 1 - 0.12 * (1 - toothPhase), 0.96 - 0.14 * (1 - toothPhase)] as const;
    const add = (px: number, py: number, pz: number): number => builder.addVertex(px, py, pz, role, { color: colour });
    const topY = options.upper ? root : edge;
    const bottomY = options.upper ? edge : root;
    rows[0]!.push(add(x, topY, z));
    rows[1]!.push(add(x, bottomY, z));
    rows[2]!.push(add(x + inward[0] * thickness, bottomY, z + inward[2] * thickness));
    rows[3]!.push(add(x + inward[0] * thickness, topY, z + inward[2] * thickness));
  }
  const archCentre = awayFrom([0, (options.top + options.bottom) / 2, options.front - options.depth * 0.6]);
  builder.bridgeRings(MATERIAL_SLOTS.teeth, rows[0]!, rows[1]!, false, archCentre);
  builder.bridgeRings(MATERIAL_SLOTS.teeth, rows[1]!, rows[2]!, false, archCentre);
  builder.bridgeRings(MATERIAL_SLOTS.teeth, rows[2]!, rows[3]!, false, archCentre);
  builder.bridgeRings(MATERIAL_SLOTS.teeth, rows[3]!, rows[0]!, false, archCentre);
}

function addTeeth(builder: MeshBuilder, layout: HeadLayout): void {
  const [, my, mz] = layout.mouthCentre;
  const front = mz + 0.72;
  addToothRow(builder, { front, halfWidth: 2.05, depth: 2.3, top: my + 1.0, bottom: my - 0.08, upper: true });
  addToothRow(builder, {
    front: front - 0.3,
    halfWidth: 1.85,
    depth: 2.1,
    top: my - 0.02,
    bottom: my - 1.0,
    upper: false,
  });
}

/** The tongue: a flattened dome on the mouth's floor, its tip behind the lower incisors. */
function addTongue(builder: MeshBuilder, layout: HeadLayout): void {
  const [, my] = layout.mouthCentre;
  const length = layout.tongueTipZ - layout.tongueBackZ;
  const rings = 12;
  const around = 16;
  const indices: number[][] = [];
  for (let r = 0; r <= rings; r++) {
    const s = r / rings; // 0 at the back, 1 at the tip
    const z = layout.tongueBackZ + length * s;
    const width = 1.65 * Math.sqrt(Math.max(0.04, 1 - ((s - 0.35) / 0.7) ** 2));
    const height = 0.55 * Math.sqrt(Math.max(0.04, 1 - ((s - 0.3) / 0.75) ** 2));
    const ring: number[] = [];
    for (let a = 0; a < around; a++) {
      const angle = (a / around) * Math.PI * 2;
      const y = my - 0.95 + height * Math.max(-0.3, Math.sin(angle));
      ring.push(builder.addVertex(width * Math.cos(angle), y, z, VERTEX_ROLES.tongue));
    }
    indices.push(ring);
  }
  const outward = awayFrom([0, my - 1.1, (layout.tongueBackZ + layout.tongueTipZ) / 2]);
  for (let r = 0; r < rings; r++)
    builder.bridgeRings(MATERIAL_SLOTS.tongue, indices[r]!, indices[r + 1]!, true, outward);
  const tip = builder.addVertex(0, my - 0.95, layout.tongueTipZ + 0.15, VERTEX_ROLES.tongue);
  builder.capRing(MATERIAL_SLOTS.tongue, indices[rings]!, tip, true, outward);
}

/** Ears: cupped, flattened ellipsoids on the sides of the skull, tilted back a little. */
function addEars(builder: MeshBuilder, layout: HeadLayout): void {
  const latitudes = 10;
  const around = 16;
  for (const side of [1, -1]) {
    const centre: Vec3 = [
      side * (layout.skullRadii[0] + 0.2),
      layout.skullCentre[1] - 0.9,
      layout.skullCentre[2] - 0.4,
    ];
    const tilt = 0.22; // rad, top of the ear towards the back
    const rings: number[][] = [];
    for (let l = 0; l <= latitudes; l++) {
      const polar = (l / latitudes) * Math.PI;
      const ring: number[] = [];
      for (let a = 0; a < around; a++) {
        const angle = (a / around) * Math.PI * 2;
        // Local frame: u outwards from the head, v up, w forwards. The outer face is hollowed into a cup.
        let u = 0.75 * Math.sin(polar) * Math.cos(angle);
        const v = 3.0 * Math.cos(polar) * (Math.cos(polar) > 0 ? 1 : 0.85);
        const w = 1.65 * Math.sin(polar) * Math.sin(angle);
        if (u > 0) u *= 1 - 0.75 * Math.sin(polar) ** 4;
        const y = v * Math.cos(tilt) + w * Math.sin(tilt);
        const z = -v * Math.sin(tilt) + w * Math.cos(tilt);
        ring.push(builder.addVertex(centre[0] + side * (u + 0.6), centre[1] + y, centre[2] + z, VERTEX_ROLES.ear));
      }
      rings.push(ring);
    }
    const outward = awayFrom(centre);
    for (let l = 0; l < latitudes; l++)
      builder.bridgeRings(MATERIAL_SLOTS.skin, rings[l]!, rings[l + 1]!, true, outward);
  }
}

/** An elliptical neck from inside the head down into a shoulder line. */
function addNeckAndShoulders(builder: MeshBuilder, layout: HeadLayout): void {
  const around = 28;
  const neckRings: number[][] = [];
  const levels = [-3, -7, -10, -13, -16, -19];
  for (const [k, y] of levels.entries()) {
    const t = k / (levels.length - 1);
    const centreZ = -3.2 - 1.6 * t;
    const flare = 1 + 0.12 * smoothstep((t - 0.6) / 0.4);
    const ring: number[] = [];
    for (let a = 0; a < around; a++) {
      const angle = (a / around) * Math.PI * 2;
      ring.push(
        builder.addVertex(5.0 * flare * Math.cos(angle), y, centreZ + 5.3 * flare * Math.sin(angle), VERTEX_ROLES.neck),
      );
    }
    neckRings.push(ring);
  }
  for (let k = 0; k + 1 < neckRings.length; k++) {
    builder.bridgeRings(MATERIAL_SLOTS.skin, neckRings[k]!, neckRings[k + 1]!, true, (p) => [p[0], 0, p[2] + 4]);
  }
  // Shoulders: the upper part of a wide flattened ellipsoid, in the clothes' colour.
  const centre: Vec3 = [0, layout.neckBase[1] - 4.5, layout.neckBase[2]];
  const radii: Vec3 = [19, 8, 10];
  const latitudes = 9;
  const shoulderRings: number[][] = [];
  for (let l = 0; l <= latitudes; l++) {
    const polar = (l / latitudes) * Math.PI * 0.62; // from the top down past the shoulders
    const ring: number[] = [];
    for (let a = 0; a < around; a++) {
      const angle = (a / around) * Math.PI * 2;
      ring.push(
        builder.addVertex(
          centre[0] + radii[0] * Math.sin(polar) * Math.cos(angle),
          centre[1] + radii[1] * Math.cos(polar),
          centre[2] + radii[2] * Math.sin(polar) * Math.sin(angle),
          VERTEX_ROLES.torso,
        ),
      );
    }
    shoulderRings.push(ring);
  }
  for (let l = 0; l < latitudes; l++) {
    builder.bridgeRings(MATERIAL_SLOTS.clothes, shoulderRings[l]!, shoulderRings[l + 1]!, true, awayFrom(centre));
  }
}
