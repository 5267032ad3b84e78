import { Vector3 } from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import { FDP_LANDMARK } from '../../../src/face/canonicalFaceData.ts';
import { posedVertexPositions } from '../../../src/face/faceRig.ts';
import { fapDirection } from '../../../src/face/fapFields.ts';
import { EYE_OPENING_CM } from '../../../src/face/neutralFace.ts';
import { MIRRORED_FAP_PAIRS } from '../../../src/fap/mirroredFapPairs.ts';
import { Mpeg4Face, constrainFaps, createFapValues, FAP_LIMITS, FAP_TABLE, type FapValues } from '../fap/faceEntry.ts';

// Lengths in cm (the rig's own unit). Positions are read through SkinnedMesh.getVertexPosition, which applies
// the morph targets and the bones on the CPU exactly as the vertex shader does.
const TOLERANCE_CM = 1e-4;

let face: Mpeg4Face;
let neutral: Float32Array;

function frame(values: Record<number, number>): FapValues {
  const faps = createFapValues();
  for (const [fap, value] of Object.entries(values)) faps[Number(fap)] = value;
  return faps;
}

/** Applies raw FAP values to the rig (no layers, no limits) and returns every vertex position, [n, 3]. */
function pose(values: Record<number, number> | FapValues): Float32Array {
  face.rig.apply(values instanceof Float32Array ? values : frame(values));
  return posedVertexPositions(face.rig);
}

function at(positions: Float32Array, vertex: number): [number, number, number] {
  return [positions[3 * vertex]!, positions[3 * vertex + 1]!, positions[3 * vertex + 2]!];
}

function fapuOf(fap: number): number {
  const unit = FAP_TABLE[fap - 1]!.fapu;
  return face.rig.fapuCm[`${unit}0` as 'MNS0'];
}

/** Vertex index of each vertex's mirror image (x → −x), or −1 where the mesh has none. */
function mirrorMap(positions: Float32Array): Int32Array {
  const key = (x: number, y: number, z: number): string => `${x.toFixed(3)},${y.toFixed(3)},${z.toFixed(3)}`;
  const byPosition = new Map<string, number>();
  for (let i = 0; i < positions.length / 3; i++) {
    byPosition.set(key(positions[3 * i]!, positions[3 * i + 1]!, positions[3 * i + 2]!), i);
  }
  const map = new Int32Array(positions.length / 3).fill(-1);
  for (let i = 0; i < map.length; i++) {
    map[i] = byPosition.get(key(-positions[3 * i]! + 0, positions[3 * i + 1]!, positions[3 * i + 2]!)) ?? -1;
  }
  return map;
}

beforeAll(async () => {
  face = await Mpeg4Face.create({ idle: false });
  neutral = Float32Array.from(face.rig.mesh.geometry.getAttribute('position').array as Float32Array);
});

describe('the default face', () => {
  it('measures its FAPU on the neutral mesh close to the canonical face figures in NOTES.md', () => {
    const fapu = face.rig.fapuCm;
    expect(fapu.ES0).toBeCloseTo(6.36, 2);
    expect(fapu.MW0).toBeCloseTo(4.91, 2);
    expect(fapu.IRISD0).toBeCloseTo(EYE_OPENING_CM, 2);
    // The lips were closed by moving each inner contour half the 0.55 cm gap: MNS0 grows by about 0.27 cm.
    expect(fapu.MNS0).toBeGreaterThan(1.91 + 0.2);
    expect(fapu.MNS0).toBeLessThan(1.91 + 0.35);
    expect(face.fapuMetres.MNS0).toBeCloseTo(fapu.MNS0 / 100, 6);
  });

  it('gives exactly the neutral mesh for all-zero FAPs', () => {
    const posed = pose({});
    let worst = 0;
    for (let i = 0; i < neutral.length; i++) worst = Math.max(worst, Math.abs(posed[i]! - neutral[i]!));
    expect(worst).toBeLessThan(1e-5);
  });

  it('lowers the chin by FAP3 × MNS0 / 1024 when the jaw opens', () => {
    for (const value of [100, 400, 900]) {
      const chin = at(pose({ 3: value }), FDP_LANDMARK['2.1']!);
      const rest = at(neutral, FDP_LANDMARK['2.1']!);
      expect(rest[1] - chin[1]).toBeCloseTo((value * face.rig.fapuCm.MNS0) / 1024, 4);
    }
  });

  it('slides the jaw forward by FAP14 and to the right by FAP15', () => {
    const chin = FDP_LANDMARK['2.1']!;
    const forward = at(pose({ 14: 300 }), chin);
    expect(forward[2] - at(neutral, chin)[2]).toBeCloseTo((300 * face.rig.fapuCm.MNS0) / 1024, 4);
    const right = at(pose({ 15: 200 }), chin);
    expect(right[0] - at(neutral, chin)[0]).toBeCloseTo((-200 * face.rig.fapuCm.MW0) / 1024, 4);
  });

  it('moves each translation FAP feature point by value × FAPU0 / 1024 along its MPEG-4 direction', () => {
    const cases: [number, string][] = [
      [4, '2.2'],
      [5, '2.3'],
      [6, '2.4'],
      [7, '2.5'],
      [8, '2.6'],
      [9, '2.7'],
      [10, '2.8'],
      [11, '2.9'],
      [12, '2.4'],
      [13, '2.5'],
      [16, '2.3'],
      [17, '2.2'],
      [18, '2.10'],
      [31, '4.1'],
      [32, '4.2'],
      [33, '4.3'],
      [34, '4.4'],
      [35, '4.5'],
      [36, '4.6'],
      [39, '5.1'],
      [40, '5.2'],
      [41, '5.3'],
      [42, '5.4'],
      [51, '8.1'],
      [52, '8.2'],
      [53, '8.3'],
      [54, '8.4'],
      [55, '8.5'],
      [56, '8.6'],
      [57, '8.7'],
      [58, '8.8'],
      [59, '8.3'],
      [60, '8.4'],
      [61, '9.1'],
      [62, '9.2'],
      [63, '9.3'],
      [64, '9.3'],
    ];
    for (const [fap, point] of cases) {
      const vertex = FDP_LANDMARK[point]!;
      const moved = at(pose({ [fap]: 256 }), vertex);
      const rest = at(neutral, vertex);
      const expected = (256 * fapuOf(fap)) / 1024;
      const direction = fapDirection(fap);
      const along =
        (moved[0] - rest[0]) * direction[0] + (moved[1] - rest[1]) * direction[1] + (moved[2] - rest[2]) * direction[2];
      expect(along, `FAP ${fap} at FDP ${point}`).toBeCloseTo(expected, 3);
    }
  });

  it('moves the upper lids down by FAP19/20 × IRISD0 / 1024 at FDPs 3.1/3.2 and the lower lids up by FAP21/22', () => {
    const irisd = face.rig.fapuCm.IRISD0;
    for (const [fap, point, sign] of [
      [19, '3.1', -1],
      [20, '3.2', -1],
      [21, '3.3', 1],
      [22, '3.4', 1],
    ] as const) {
      const vertex = FDP_LANDMARK[point]!;
      for (const value of [300, -300]) {
        const dy = at(pose({ [fap]: value }), vertex)[1] - at(neutral, vertex)[1];
        expect(dy, `FAP ${fap} = ${value}`).toBeCloseTo((sign * value * irisd) / 1024, 4);
      }
    }
  });

  it('shuts the eye exactly when upper and lower lid FAPs sum to 1024', () => {
    for (const [upperValue, lowerValue] of [
      [1024, 0],
      [600, 424],
      [0, 1024],
    ] as const) {
      const posed = pose({ 19: upperValue, 21: lowerValue, 20: upperValue, 22: lowerValue });
      for (const [upper, lower] of [
        ['3.1', '3.3'],
        ['3.2', '3.4'],
      ] as const) {
        const top = at(posed, FDP_LANDMARK[upper]!);
        const bottom = at(posed, FDP_LANDMARK[lower]!);
        expect(Math.hypot(top[0] - bottom[0], top[1] - bottom[1], top[2] - bottom[2])).toBeLessThan(TOLERANCE_CM * 10);
      }
    }
  });

  it('mirrors every left FAP onto its right partner', () => {
    const mirror = mirrorMap(neutral);
    const paired = mirror.filter((m) => m >= 0).length / mirror.length;
    expect(paired).toBeGreaterThan(0.95);
    for (const [left, right] of MIRRORED_FAP_PAIRS) {
      const a = pose({ [left]: 300 });
      const b = pose({ [right]: 300 });
      let worst = 0;
      for (let i = 0; i < mirror.length; i++) {
        const m = mirror[i]!;
        if (m < 0) continue;
        // Mirror of vertex i's offset under `left` = vertex m's offset under `right`.
        const da = [
          a[3 * i]! - neutral[3 * i]!,
          a[3 * i + 1]! - neutral[3 * i + 1]!,
          a[3 * i + 2]! - neutral[3 * i + 2]!,
        ];
        const db = [
          b[3 * m]! - neutral[3 * m]!,
          b[3 * m + 1]! - neutral[3 * m + 1]!,
          b[3 * m + 2]! - neutral[3 * m + 2]!,
        ];
        worst = Math.max(worst, Math.abs(-da[0]! - db[0]!), Math.abs(da[1]! - db[1]!), Math.abs(da[2]! - db[2]!));
      }
      expect(worst, `FAP ${left} vs ${right}`).toBeLessThan(1e-3);
    }
  });

  it('keeps the upper lip FAPs off the lower lip and the upper lid FAPs off the lower lid', () => {
    const lowerLip = [14, 17, 402, 178, 405, 181];
    const upperLip = [13, 0, 311, 81, 269, 39];
    for (const fap of [4, 8, 9, 17, 51, 55, 56]) {
      const posed = pose({ [fap]: 400 });
      for (const vertex of lowerLip) expect(at(posed, vertex)).toEqual(at(neutral, vertex));
    }
    for (const fap of [5, 10, 11, 16, 52, 57, 58]) {
      const posed = pose({ [fap]: 400 });
      for (const vertex of upperLip) expect(at(posed, vertex)).toEqual(at(neutral, vertex));
    }
    const posedLid = pose({ 19: 500 });
    for (const vertex of [374, 380, 373]) expect(at(posedLid, vertex)).toEqual(at(neutral, vertex));
  });

  it('never lets the lips cross or the lids pass each other, and stays finite, for extreme and broken input', () => {
    const upperLower: [number, number][] = [
      [13, 14],
      [FDP_LANDMARK['2.6']!, FDP_LANDMARK['2.8']!],
      [FDP_LANDMARK['2.7']!, FDP_LANDMARK['2.9']!],
    ];
    let seed = 7;
    const random = (): number => ((seed = (seed * 16807) % 2147483647) / 2147483647) * 2 - 1;
    for (let trial = 0; trial < 40; trial++) {
      const values = createFapValues();
      for (let fap = 3; fap <= 68; fap++) values[fap] = random() * (trial < 20 ? 3000 : 1e7);
      if (trial % 5 === 0) values[4] = Number.NaN;
      if (trial % 7 === 0) values[19] = Number.POSITIVE_INFINITY;
      constrainFaps(values, face.rig.lipClearance);
      for (let fap = 1; fap <= 68; fap++) {
        const limit = FAP_LIMITS[fap];
        if (limit) {
          expect(values[fap]).toBeGreaterThanOrEqual(limit[0]);
          expect(values[fap]).toBeLessThanOrEqual(limit[1]);
        }
      }
      // Compare in the head's own frame: head rotation (48-50) turns both lips alike.
      values[48] = values[49] = values[50] = 0;
      const posed = pose(values);
      expect(posed.every(Number.isFinite)).toBe(true);
      for (const [upper, lower] of upperLower) {
        expect(at(posed, upper)[1]).toBeGreaterThanOrEqual(at(posed, lower)[1] - 0.02);
      }
      for (const [upper, lower] of [
        ['3.1', '3.3'],
        ['3.2', '3.4'],
      ] as const) {
        expect(at(posed, FDP_LANDMARK[upper]!)[1]).toBeGreaterThanOrEqual(at(posed, FDP_LANDMARK[lower]!)[1] - 1e-3);
      }
    }
  });

  it("turns the eyeballs with FAPs 23-26: positive yaw looks to the face's left, positive pitch looks down", () => {
    pose({ 23: 20_000, 24: 20_000 });
    const gaze = new Vector3(0, 0, 1);
    for (const eye of [face.rig.eyes.left, face.rig.eyes.right]) {
      const direction = gaze.clone().applyQuaternion(eye.pivot.quaternion);
      expect(direction.x).toBeCloseTo(Math.sin(0.2), 5);
    }
    pose({ 25: 20_000 });
    expect(gaze.clone().applyQuaternion(face.rig.eyes.left.pivot.quaternion).y).toBeCloseTo(-Math.sin(0.2), 5);
  });

  it("turns the head about FDP 7.1: FAP48 > 0 pitches the nose down, FAP49 > 0 turns it to the face's left", () => {
    const nose = FDP_LANDMARK['9.3']!;
    const down = at(pose({ 48: 10_000 }), nose);
    expect(down[1]).toBeLessThan(at(neutral, nose)[1] - 0.5);
    const left = at(pose({ 49: 10_000 }), nose);
    expect(left[0]).toBeGreaterThan(at(neutral, nose)[0] + 0.5);
    const roll = at(pose({ 50: 10_000 }), FDP_LANDMARK['11.1']!);
    expect(roll[0]).toBeLessThan(at(neutral, FDP_LANDMARK['11.1']!)[0] - 0.5);
  });
});

describe('data-derived lip fields', () => {
  it('move the lips as the regression on tracked video says (fields: data), unlike the hand-tuned default', async () => {
    const { DATA_FAP_FIELDS } = await import('../../../src/face/dataFapFields.ts');
    const data = await Mpeg4Face.create({ idle: false, fields: 'data' });
    // FAP 51 (top outer lip): pick a landmark the data says it moves, other than any lip feature point.
    const flat = DATA_FAP_FIELDS[51]!;
    const featurePoints = new Set(Object.values(FDP_LANDMARK));
    let landmark = -1;
    let coefficient: number[] = [];
    for (let i = 0; i < flat.length; i += 4) {
      if (!featurePoints.has(flat[i]!) && Math.abs(flat[i + 2]!) > 0.3) {
        landmark = flat[i]!;
        coefficient = [flat[i + 1]!, flat[i + 2]!, flat[i + 3]!];
        break;
      }
    }
    expect(landmark).toBeGreaterThanOrEqual(0);
    data.rig.apply(frame({ 51: 1024 }));
    data.rig.root.updateMatrixWorld(true);
    const moved = data.rig.mesh.getVertexPosition(landmark, new Vector3());
    const rest = at(neutral, landmark);
    expect(moved.x - rest[0]).toBeCloseTo(coefficient[0]! * data.rig.fapuCm.MNS0, 3);
    expect(moved.y - rest[1]).toBeCloseTo(coefficient[1]! * data.rig.fapuCm.MNS0, 3);
    expect(moved.z - rest[2]).toBeCloseTo(coefficient[2]! * data.rig.fapuCm.MNS0, 3);
    const handTarget = face.rig.targets.find((target) => target.name === 'FAP51')!;
    const dataTarget = data.rig.targets.find((target) => target.name === 'FAP51')!;
    let difference = 0;
    for (let i = 0; i < 468 * 3; i++) difference += Math.abs(handTarget.offsets[i]! - dataTarget.offsets[i]!);
    expect(difference).toBeGreaterThan(0.1);
    data.dispose();
  });
});
