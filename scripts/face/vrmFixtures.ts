// The avatar fixtures of tests/fixtures/avatars/ (written by scripts/face/build-vrm-fixtures.mjs, checked fresh by
// tests/unit/retarget/avatarFixtures.test.ts): small, deterministic files in the formats people's avatars come in.
//  - a VRM 1.0 file (glTF + VRMC_vrm: meta, the 15 required humanoid bones plus neck and eyes, bone look-at,
//    expression presets bound to morph targets),
//  - a VRM 0.x file (glTF + VRM: meta, humanoid, firstPerson look-at, blendShapeMaster with 0.x preset names),
//  - a Ready Player Me / Avaturn-style glTF: ARKit-52 and the 15 Oculus visemes (`viseme_*`) on Wolf3D_Head and
//    Wolf3D_Teeth, under an Armature with RPM's bone names.
// The "head" is a box whose morph targets each move one vertex, so an influence is easy to read back. Its morph
// names in the VRM files are deliberately not preset names (MTH_A, not aa): only the VRM expressions bind them.
// Built on glbWriter.ts; the VRM extensions are added to its JSON chunk here.

import { ARKIT_BLENDSHAPES, OCULUS_VISEMES, VRM0_NAMES } from '../../src/retarget/index.ts';
import { writeGlb, type GlbScene } from './glbWriter.ts';

type Vec3 = [number, number, number];

/** VRM 1.0 preset → this fixture's morph-target name (what a VRoid-like exporter would call it). */
export const VRM_FIXTURE_MORPHS = {
  aa: 'MTH_A',
  ih: 'MTH_I',
  ou: 'MTH_U',
  ee: 'MTH_E',
  oh: 'MTH_O',
  blink: 'EYE_Close',
  blinkLeft: 'EYE_Close_L',
  blinkRight: 'EYE_Close_R',
  happy: 'ALL_Joy',
  angry: 'ALL_Angry',
  sad: 'ALL_Sorrow',
  relaxed: 'ALL_Fun',
  surprised: 'ALL_Surprised',
} as const;

const BOX_POSITIONS = [-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1];
const BOX_INDICES = [
  0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5,
];

/** A box of half-size `halfSizeMetres` around `centre`, with one morph target per name (each lifts one corner). */
function boxMesh(name: string, morphNames: readonly string[], halfSizeMetres: number, centre: Vec3) {
  const positions = Float32Array.from(BOX_POSITIONS, (value, i) => value * halfSizeMetres + centre[i % 3]!);
  const targets = morphNames.map((_, i) => {
    const offsets = new Float32Array(positions.length);
    offsets[3 * (i % 8) + 1] = halfSizeMetres / 2;
    return { positions: offsets };
  });
  return {
    name,
    primitives: [{ positions, indices: Uint32Array.from(BOX_INDICES), material: 0, targets }],
    targetNames: [...morphNames],
  };
}

interface Humanoid {
  scene: GlbScene;
  /** Humanoid bone name → node index. */
  bones: Record<string, number>;
  /** The node holding the face mesh, and the mesh's index. */
  faceNode: number;
  faceMesh: number;
}

/**
 * A humanoid node tree (metres, hips 1 m above the floor) facing +z (VRM 1.0) or -z (VRM 0.x): the avatar's own
 * left is +x when it faces +z and -x when it faces -z.
 */
function humanoid(facing: '+z' | '-z', morphNames: readonly string[]): Humanoid {
  const f = facing === '+z' ? 1 : -1;
  const left = f; // x of the avatar's own left side
  const joints: { bone: string; parent: string | null; at: Vec3 }[] = [
    { bone: 'hips', parent: null, at: [0, 1, 0] },
    { bone: 'spine', parent: 'hips', at: [0, 0.1, 0] },
    { bone: 'chest', parent: 'spine', at: [0, 0.15, 0] },
    { bone: 'neck', parent: 'chest', at: [0, 0.25, 0] },
    { bone: 'head', parent: 'neck', at: [0, 0.1, 0] },
    { bone: 'leftEye', parent: 'head', at: [0.03 * left, 0.07, 0.08 * f] },
    { bone: 'rightEye', parent: 'head', at: [-0.03 * left, 0.07, 0.08 * f] },
    { bone: 'leftUpperArm', parent: 'chest', at: [0.18 * left, 0.2, 0] },
    { bone: 'leftLowerArm', parent: 'leftUpperArm', at: [0.25 * left, 0, 0] },
    { bone: 'leftHand', parent: 'leftLowerArm', at: [0.25 * left, 0, 0] },
    { bone: 'rightUpperArm', parent: 'chest', at: [-0.18 * left, 0.2, 0] },
    { bone: 'rightLowerArm', parent: 'rightUpperArm', at: [-0.25 * left, 0, 0] },
    { bone: 'rightHand', parent: 'rightLowerArm', at: [-0.25 * left, 0, 0] },
    { bone: 'leftUpperLeg', parent: 'hips', at: [0.09 * left, -0.05, 0] },
    { bone: 'leftLowerLeg', parent: 'leftUpperLeg', at: [0, -0.45, 0] },
    { bone: 'leftFoot', parent: 'leftLowerLeg', at: [0, -0.45, 0] },
    { bone: 'rightUpperLeg', parent: 'hips', at: [-0.09 * left, -0.05, 0] },
    { bone: 'rightLowerLeg', parent: 'rightUpperLeg', at: [0, -0.45, 0] },
    { bone: 'rightFoot', parent: 'rightLowerLeg', at: [0, -0.45, 0] },
  ];
  const bones: Record<string, number> = {};
  // Node 0 is the scene root; joints follow in order; the face mesh node comes last.
  const nodes: GlbScene['nodes'] = [{ name: 'Root', children: [] }];
  for (const joint of joints) {
    bones[joint.bone] = nodes.length;
    nodes.push({ name: `J_${joint.bone}`, translation: joint.at, children: [] });
    nodes[joint.parent === null ? 0 : bones[joint.parent]!]!.children!.push(bones[joint.bone]!);
  }
  const faceNode = nodes.length;
  nodes.push({ name: 'Face', mesh: 0 });
  nodes[bones.head!]!.children!.push(faceNode);
  return {
    scene: {
      materials: [{ name: 'skin', color: [0.8, 0.6, 0.5, 1], roughness: 0.6 }],
      meshes: [boxMesh('FaceMesh', morphNames, 0.08, [0, 0.08, 0])],
      nodes,
      roots: [0],
      extras: { speechface: 'test avatar written by scripts/face/build-vrm-fixtures.mjs' },
    },
    bones,
    faceNode,
    faceMesh: 0,
  };
}

/** Adds `extensions` (and their names to `extensionsUsed`) to a GLB's JSON chunk. */
function withExtensions(glb: Uint8Array, extensions: Record<string, unknown>): Uint8Array {
  const view = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  const jsonLength = view.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLength)).trimEnd()) as Record<
    string,
    unknown
  >;
  json.extensionsUsed = Object.keys(extensions);
  json.extensions = extensions;
  const bin = glb.subarray(20 + jsonLength);
  const text = new TextEncoder().encode(JSON.stringify(json));
  const paddedLength = Math.ceil(text.length / 4) * 4;
  const out = new Uint8Array(20 + paddedLength + bin.length);
  const outView = new DataView(out.buffer);
  outView.setUint32(0, 0x46546c67, true); // 'glTF'
  outView.setUint32(4, 2, true);
  outView.setUint32(8, out.length, true);
  outView.setUint32(12, paddedLength, true);
  outView.setUint32(16, 0x4e4f534a, true); // 'JSON'
  out.set(text, 20);
  out.fill(0x20, 20 + text.length, 20 + paddedLength);
  out.set(bin, 20 + paddedLength);
  return out;
}

const PRESETS = Object.keys(VRM_FIXTURE_MORPHS) as (keyof typeof VRM_FIXTURE_MORPHS)[];
/** Look-at range maps 1:1 up to 30°: the eyes turn as far as asked, so a test can check the angle. */
const LOOK_RANGE = { inputMaxValue: 30, outputScale: 30 };
const VRM1_HUMANOID_BONES = [
  'hips',
  'spine',
  'chest',
  'neck',
  'head',
  'leftEye',
  'rightEye',
  'leftUpperArm',
  'leftLowerArm',
  'leftHand',
  'rightUpperArm',
  'rightLowerArm',
  'rightHand',
  'leftUpperLeg',
  'leftLowerLeg',
  'leftFoot',
  'rightUpperLeg',
  'rightLowerLeg',
  'rightFoot',
];

/** A VRM 1.0 file (`VRMC_vrm` 1.0), facing +z. */
export function buildVrm1Fixture(): Uint8Array {
  const { scene, bones, faceNode } = humanoid(
    '+z',
    PRESETS.map((preset) => VRM_FIXTURE_MORPHS[preset]),
  );
  const preset = Object.fromEntries(
    PRESETS.map((name, index) => [
      name,
      {
        morphTargetBinds: [{ node: faceNode, index, weight: 1 }],
        isBinary: false,
        overrideBlink: 'none',
        overrideLookAt: 'none',
        overrideMouth: 'none',
      },
    ]),
  );
  return withExtensions(writeGlb(scene), {
    VRMC_vrm: {
      specVersion: '1.0',
      meta: {
        name: 'speechface VRM 1.0 test avatar',
        version: '1',
        authors: ['speechface'],
        licenseUrl: 'https://vrm.dev/licenses/1.0/',
        avatarPermission: 'everyone',
        commercialUsage: 'corporation',
        creditNotation: 'unnecessary',
        allowRedistribution: true,
        modification: 'allowModificationRedistribution',
      },
      humanoid: {
        humanBones: Object.fromEntries(VRM1_HUMANOID_BONES.map((bone) => [bone, { node: bones[bone]! }])),
      },
      lookAt: {
        type: 'bone',
        offsetFromHeadBone: [0, 0.07, 0.08],
        rangeMapHorizontalInner: LOOK_RANGE,
        rangeMapHorizontalOuter: LOOK_RANGE,
        rangeMapVerticalDown: LOOK_RANGE,
        rangeMapVerticalUp: LOOK_RANGE,
      },
      expressions: { preset },
    },
  });
}

/** A VRM 0.x file (`VRM` extension, specVersion 0.0), facing -z as 0.x avatars do. */
export function buildVrm0Fixture(): Uint8Array {
  const { scene, bones, faceMesh } = humanoid(
    '-z',
    PRESETS.map((preset) => VRM_FIXTURE_MORPHS[preset]),
  );
  const degreeMap = { curve: [0, 0, 0, 1, 1, 1, 1, 0], xRange: 30, yRange: 30 };
  return withExtensions(writeGlb(scene), {
    VRM: {
      exporterVersion: 'speechface scripts/face/build-vrm-fixtures.mjs',
      specVersion: '0.0',
      meta: {
        title: 'speechface VRM 0.x test avatar',
        version: '1',
        author: 'speechface',
        allowedUserName: 'Everyone',
        violentUssageName: 'Allow',
        sexualUssageName: 'Disallow',
        commercialUssageName: 'Allow',
        licenseName: 'CC0',
      },
      humanoid: {
        humanBones: VRM1_HUMANOID_BONES.map((bone) => ({ bone, node: bones[bone]!, useDefaultValues: true })),
      },
      firstPerson: {
        firstPersonBone: bones.head!,
        firstPersonBoneOffset: { x: 0, y: 0.07, z: -0.08 },
        meshAnnotations: [],
        lookAtTypeName: 'Bone',
        lookAtHorizontalInner: degreeMap,
        lookAtHorizontalOuter: degreeMap,
        lookAtVerticalDown: degreeMap,
        lookAtVerticalUp: degreeMap,
      },
      blendShapeMaster: {
        blendShapeGroups: PRESETS.map((name, index) => ({
          // 0.x has no 'surprised' preset: VRoid exports it as the custom group 'Surprised'.
          name: VRM0_NAMES[name]?.toUpperCase() ?? 'Surprised',
          presetName: VRM0_NAMES[name] ?? 'unknown',
          binds: [{ mesh: faceMesh, index, weight: 100 }],
          materialValues: [],
          isBinary: false,
        })),
      },
      secondaryAnimation: { boneGroups: [], colliderGroups: [] },
      materialProperties: [],
    },
  });
}

/** Ready Player Me's names: ARKit-52 then the 15 Oculus visemes, on the head and (as RPM does) the teeth. */
export function buildArkitVisemesFixture(): Uint8Array {
  const visemes = OCULUS_VISEMES.map((name) => `viseme_${name}`);
  const morphNames = [...ARKIT_BLENDSHAPES, ...visemes];
  const teethNames = ['jawOpen', 'mouthOpen', ...visemes];
  const scene: GlbScene = {
    materials: [{ name: 'Wolf3D_Skin', color: [0.8, 0.6, 0.5, 1], roughness: 0.6 }],
    meshes: [
      boxMesh('Wolf3D_Head', morphNames, 0.08, [0, 1.6, 0]),
      boxMesh('Wolf3D_Teeth', teethNames, 0.02, [0, 1.55, 0.05]),
    ],
    nodes: [
      { name: 'Armature', children: [1, 9, 10] },
      { name: 'Hips', children: [2], translation: [0, 1, 0] },
      { name: 'Spine', children: [3], translation: [0, 0.1, 0] },
      { name: 'Spine1', children: [4], translation: [0, 0.12, 0] },
      { name: 'Spine2', children: [5], translation: [0, 0.13, 0] },
      { name: 'Neck', children: [6], translation: [0, 0.15, 0] },
      { name: 'Head', children: [7, 8, 11], translation: [0, 0.1, 0] },
      { name: 'LeftEye', translation: [0.03, 0.07, 0.08] },
      { name: 'RightEye', translation: [-0.03, 0.07, 0.08] },
      { name: 'Wolf3D_Head', mesh: 0 },
      { name: 'Wolf3D_Teeth', mesh: 1 },
      { name: 'HeadTop_End', translation: [0, 0.2, 0] },
    ],
    roots: [0],
    extras: { speechface: 'test avatar written by scripts/face/build-vrm-fixtures.mjs (Ready Player Me names)' },
  };
  return writeGlb(scene);
}

/** Each fixture's file name in tests/fixtures/avatars/ and its builder. */
export const AVATAR_FIXTURES: Readonly<Record<string, () => Uint8Array>> = {
  'vrm1-face.vrm': buildVrm1Fixture,
  'vrm0-face.vrm': buildVrm0Fixture,
  'arkit-visemes-face.glb': buildArkitVisemesFixture,
};
