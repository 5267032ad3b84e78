// Assembles the default head as three.js objects: one skinned mesh (FAP morph targets + neck, head and jaw
// bones) and two eyeballs, and applies a composed FAP frame to them. Lengths inside are cm; the caller scales.

import {
  Bone,
  BufferGeometry,
  Float32BufferAttribute,
  Group,
  Object3D,
  Skeleton,
  SkinnedMesh,
  Uint16BufferAttribute,
  type Material,
  type Mesh,
  Vector3,
} from 'three';
import { FAP_ANGLE_UNIT_RAD, type FapValues } from '../fap/fapFrame.ts';
import type { LipClearance } from '../fap/fapLimits.ts';
import { buildEye, type EyeParts } from './eyeGeometry.ts';
import { buildFapMorphTargets, type DataFapFields, type FapMorphTarget } from './fapFields.ts';
import { measureFapu0, type Fapu0 } from './fapu.ts';
import { buildHead, type HeadLayout } from './headGeometry.ts';
import { ContourProfile, landmarkAt, smoothstep, type Vec3 } from './landmarkGeometry.ts';
import { VERTEX_ROLES, type MeshBuilder } from './meshBuilder.ts';
import { neutralLandmarkPositions } from './neutralFace.ts';
import type { FaceMaterials } from './faceMaterials.ts';

const BONE = { neck: 0, head: 1, jaw: 2 } as const;
/** Share of the hinge's backward chin swing that the condyles' forward glide cancels. */
const CONDYLE_GLIDE = 0.6;

export interface FaceRig {
  readonly root: Group;
  readonly mesh: SkinnedMesh;
  readonly bones: { neck: Bone; head: Bone; jaw: Bone };
  readonly eyes: { left: EyeParts; right: EyeParts };
  readonly targets: readonly FapMorphTarget[];
  readonly layout: HeadLayout;
  /** FAPU0 measured on the neutral landmarks, cm. */
  readonly fapuCm: Fapu0;
  readonly lipClearance: LipClearance;
  /** Neutral landmark positions, [478, 3] flattened, cm. */
  readonly landmarks: Float32Array;
  /** Landmark 152 (FDP 2.1, bottom of the chin) relative to the jaw pivot, cm. */
  readonly chinFromPivot: Vec3;
  /** Applies a composed, already-constrained FAP frame. */
  apply(values: FapValues): void;
  dispose(): void;
}

/**
 * Every head vertex where the rig's current pose puts it, [vertices, 3] flattened, cm: morph targets and bones
 * applied on the CPU exactly as the vertex shader does (SkinnedMesh.getVertexPosition). For tests and bakes.
 */
export function posedVertexPositions(rig: FaceRig): Float32Array {
  rig.root.updateMatrixWorld(true);
  const count = rig.mesh.geometry.getAttribute('position').count;
  const out = new Float32Array(count * 3);
  const v = new Vector3();
  for (let i = 0; i < count; i++) {
    rig.mesh.getVertexPosition(i, v);
    out.set([v.x, v.y, v.z], 3 * i);
  }
  return out;
}

/**
 * Builds the head. `dataFields`: the data-derived lip fields (`loadDataFapFields()`) for `fields: 'data'`, or
 * null for the hand-tuned ones.
 */
export function buildFaceRig(materials: FaceMaterials, dataFields: DataFapFields | null = null): FaceRig {
  const landmarks = neutralLandmarkPositions();
  const fapu = measureFapu0(landmarks);
  const { builder, layout } = buildHead(landmarks);
  const targets = buildFapMorphTargets(builder, landmarks, layout, fapu, dataFields);
  const geometry = buildGeometry(builder, targets, landmarks, layout);

  const neck = new Bone();
  neck.name = 'neck';
  neck.position.fromArray(layout.neckBase);
  const head = new Bone();
  head.name = 'head';
  head.position.fromArray(subtract(layout.spineTop, layout.neckBase));
  const jaw = new Bone();
  jaw.name = 'jaw';
  jaw.position.fromArray(subtract(layout.jawPivot, layout.spineTop));
  neck.add(head);
  head.add(jaw);

  const mesh = new SkinnedMesh(geometry, materials.headSlots);
  mesh.name = 'head';
  const root = new Group();
  root.add(neck, mesh);
  root.updateMatrixWorld(true);
  mesh.bind(new Skeleton([neck, head, jaw]));
  mesh.frustumCulled = false; // morphs and bones move it beyond its bind-pose bounds

  const eyes = {
    left: buildEye(layout.eyeCentreLeft, layout, materials, 'left'),
    right: buildEye(layout.eyeCentreRight, layout, materials, 'right'),
  };
  head.add(eyes.left.pivot, eyes.right.pivot);
  eyes.left.pivot.position.fromArray(subtract(layout.eyeCentreLeft, layout.spineTop));
  eyes.right.pivot.position.fromArray(subtract(layout.eyeCentreRight, layout.spineTop));

  const chinFromPivot = subtract(landmarkAt(landmarks, 152), layout.jawPivot);
  const jawRest = jaw.position.clone();
  const eyeRest = { left: eyes.left.pivot.position.clone(), right: eyes.right.pivot.position.clone() };
  const influences = mesh.morphTargetInfluences!;

  // [eye, yaw FAP, pitch FAP, thrust FAP, dilation FAP, rest position]: built once, read every frame.
  const eyeFaps = [
    [eyes.left, 23, 25, 27, 29, eyeRest.left],
    [eyes.right, 24, 26, 28, 30, eyeRest.right],
  ] as const;

  const apply = (values: FapValues): void => {
    for (let i = 0; i < targets.length; i++) {
      const target = targets[i]!;
      const value = values[target.fap]!;
      const part =
        target.polarity === 'positive'
          ? Math.max(0, value)
          : target.polarity === 'negative'
            ? Math.min(0, value)
            : value;
      influences[i] = part / target.referenceValue;
    }
    // Jaw: FAP 3 lowers the chin by FAP3 × MNS0 / 1024 through a rotation about the jaw pivot; 14 and 15 slide it.
    // A pure hinge would swing the chin back by more than it drops; the condyles glide forward as the jaw opens,
    // which we model as a forward slide of CONDYLE_GLIDE × the hinge's backward swing (it leaves y unchanged).
    const angle = jawAngleForChinDrop(chinFromPivot, (values[3]! * fapu.MNS0) / 1024);
    const swingBack = chinFromPivot[2] - (chinFromPivot[1] * Math.sin(angle) + chinFromPivot[2] * Math.cos(angle));
    jaw.rotation.set(angle, 0, 0);
    jaw.position.set(
      jawRest.x - (values[15]! * fapu.MW0) / 1024,
      jawRest.y,
      jawRest.z + (values[14]! * fapu.MNS0) / 1024 + CONDYLE_GLIDE * swingBack,
    );
    // Head about FDP 7.1: pitch + = down (about +x), yaw + = to the face's left (about +y), roll + = to its right.
    head.rotation.set(
      values[48]! * FAP_ANGLE_UNIT_RAD,
      values[49]! * FAP_ANGLE_UNIT_RAD,
      values[50]! * FAP_ANGLE_UNIT_RAD,
      'YXZ',
    );
    // Eyes: yaw + = left for both (not mirrored), pitch + = down; thrust in ES; pupil dilation in IRISD.
    for (const [eye, yaw, pitch, thrust, dilate, rest] of eyeFaps) {
      eye.pivot.rotation.set(values[pitch]! * FAP_ANGLE_UNIT_RAD, values[yaw]! * FAP_ANGLE_UNIT_RAD, 0, 'YXZ');
      eye.pivot.position.set(rest.x, rest.y, rest.z + (values[thrust]! * fapu.ES0) / 1024);
      const diameter = eye.pupilDiameter + (values[dilate]! * fapu.IRISD0) / 1024;
      const scale = Math.min(2.4, Math.max(0.3, diameter / eye.pupilDiameter));
      eye.pupil.scale.set(scale, scale, 1);
    }
  };

  const lipClearance = measureLipClearance(landmarks, fapu);
  return {
    root,
    mesh,
    bones: { neck, head, jaw },
    eyes,
    targets,
    layout,
    fapuCm: fapu,
    lipClearance,
    landmarks,
    chinFromPivot,
    apply,
    dispose: () => {
      geometry.dispose();
      for (const eye of [eyes.left, eyes.right]) {
        eye.pivot.traverse((object) => (object as Mesh).geometry?.dispose());
      }
    },
  };
}

/** The jaw rotation (rad, about +x, positive opens) that lowers the chin point by `drop` cm. */
export function jawAngleForChinDrop(chinFromPivot: Vec3, drop: number): number {
  // The chin at r = (y, z) = |r| (cos β, sin β) from the pivot goes to y' = |r| cos(β + θ) when the jaw turns by θ
  // about +x; with the chin in front of the pivot (z ≥ 0, β in [0, π]) that gives θ = acos((y − drop)/|r|) − β.
  // A drop beyond |r| + y saturates at the chin straight below the pivot.
  const [, y, z] = chinFromPivot;
  const radius = Math.hypot(y, z);
  const cosine = Math.min(1, Math.max(-1, (y - drop) / radius));
  return Math.acos(cosine) - Math.atan2(z, y);
}

function measureLipClearance(landmarks: Float32Array, fapu: Fapu0): LipClearance {
  const toFap = (cm: number): number => (cm * 1024) / fapu.MNS0;
  const innerUpper = new ContourProfile(landmarks, 'lipsInnerUpper').yAt(0);
  const innerLower = new ContourProfile(landmarks, 'lipsInnerLower').yAt(0);
  const outerUpper = new ContourProfile(landmarks, 'lipsOuterUpper').yAt(0);
  const outerLower = new ContourProfile(landmarks, 'lipsOuterLower').yAt(0);
  // A lip may be squeezed to 30 % of its height before its outer contour reaches the inner one.
  return {
    innerGap: Math.max(0, toFap(innerUpper - innerLower)),
    upperCompression: toFap(0.7 * (outerUpper - innerUpper)),
    lowerCompression: toFap(0.7 * (innerLower - outerLower)),
  };
}

function subtract(a: Vec3, b: Vec3): Vec3 {
  return [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
}

/** Share of a vertex that follows the jaw: the chin and under-jaw, fading out at the lower lip and the neck. */
function jawWeight(p: Vec3, outerLower: ContourProfile, layout: HeadLayout): number {
  const cornerX = outerLower.maxX;
  const x = Math.min(cornerX, Math.max(-cornerX, p[0]));
  const lipLine = outerLower.yAt(x) - 0.15;
  const ramp = 2.0 + Math.max(0, Math.abs(p[0]) - cornerX) * 0.5;
  const below = smoothstep((lipLine - p[1]) / ramp);
  const front = smoothstep((p[2] - (layout.jawPivot[2] - 1.5)) / 3.0);
  return below * front;
}

function buildGeometry(
  builder: MeshBuilder,
  targets: readonly FapMorphTarget[],
  landmarks: Float32Array,
  layout: HeadLayout,
): BufferGeometry {
  const geometry = new BufferGeometry();
  const count = builder.vertexCount;
  geometry.setAttribute('position', new Float32BufferAttribute(builder.positions, 3));
  geometry.setAttribute('color', new Float32BufferAttribute(builder.colors, 3));
  const { indices, groups } = builder.indexGroups();
  geometry.setIndex(indices);
  for (const group of groups) geometry.addGroup(group.start, group.count, group.slot);

  const outerLower = new ContourProfile(landmarks, 'lipsOuterLower');
  const skinIndex = new Uint16Array(count * 4);
  const skinWeight = new Float32Array(count * 4);
  const neckTop = -4;
  const neckBottom = -16;
  for (let v = 0; v < count; v++) {
    const role = builder.roles[v]!;
    const source = builder.fieldSources[v]!;
    let jaw = 0;
    let head = 1;
    if (role === VERTEX_ROLES.tongue) jaw = 1;
    else if (role === VERTEX_ROLES.mouthLower) jaw = source === v ? 1 : 1 - 0.6 * builder.fieldScales[v]!;
    else if (role === VERTEX_ROLES.mouthUpper) jaw = 0;
    else if (role === VERTEX_ROLES.neck)
      head = smoothstep((builder.position(v)[1] - neckBottom) / (neckTop - neckBottom));
    else if (role === VERTEX_ROLES.torso) head = 0;
    else if (role !== VERTEX_ROLES.lipRoll) jaw = jawWeight(builder.position(source), outerLower, layout);
    head -= jaw;
    skinIndex.set([BONE.head, BONE.jaw, BONE.neck, 0], 4 * v);
    skinWeight.set([head, jaw, 1 - head - jaw, 0], 4 * v);
  }
  geometry.setAttribute('skinIndex', new Uint16BufferAttribute(skinIndex, 4));
  geometry.setAttribute('skinWeight', new Float32BufferAttribute(skinWeight, 4));

  geometry.computeVertexNormals();
  const baseNormals = geometry.getAttribute('normal').array as Float32Array;
  const scratch = new BufferGeometry();
  scratch.setIndex(indices);
  const positions: Float32BufferAttribute[] = [];
  const normals: Float32BufferAttribute[] = [];
  for (const target of targets) {
    positions.push(new Float32BufferAttribute(target.offsets, 3));
    // Morphed normals, baked at the reference value, as offsets from the neutral normals.
    const moved = Float32Array.from(builder.positions);
    for (let i = 0; i < moved.length; i++) moved[i] = moved[i]! + target.offsets[i]!;
    scratch.setAttribute('position', new Float32BufferAttribute(moved, 3));
    scratch.computeVertexNormals();
    const normal = scratch.getAttribute('normal').array as Float32Array;
    const delta = new Float32Array(normal.length);
    for (let i = 0; i < normal.length; i++) delta[i] = normal[i]! - baseNormals[i]!;
    normals.push(new Float32BufferAttribute(delta, 3));
  }
  scratch.dispose();
  geometry.morphAttributes.position = positions;
  geometry.morphAttributes.normal = normals;
  geometry.morphTargetsRelative = true;
  geometry.computeBoundingSphere();
  return geometry;
}

export type { Material, Object3D };
