// Builds the two test avatars from the default face: one with ARKit-52 morph targets and one with VRM-style
// preset morph targets (aa, ih, ou, ee, oh, blink, happy, ...), each target baked by posing the face's own rig
// (morph fields + jaw bone) with the shape's FAP frame. Eyes are separate nodes (LeftEye / RightEye) that a
// binding turns as bones; the head is a node (Head) at FDP 7.1. Metres, facing +z.

import { BufferAttribute, BufferGeometry, Color, type Mesh, type MeshStandardMaterial } from 'three';
import {
  ARKIT_BLENDSHAPES,
  ARKIT_FAP_SIGNATURES,
  EXPRESSION_PRESETS,
  Mpeg4Face,
  VISEME_PRESETS,
  addPreset,
  constrainFaps,
  createFapValues,
  type FapPreset,
} from '../../src/index.ts';
import { posedVertexPositions } from '../../src/face/faceRig.ts';
import { writeGlb, type GlbPrimitive, type GlbScene } from './glbWriter.ts';

const METRES_PER_CM = 0.01;

/** VRM-style presets and the FAP frames they stand for (VRM vowels are MPEG-4 visemes 10-14). */
const VRM_SHAPES: Record<string, FapPreset> = {
  aa: VISEME_PRESETS[10]!,
  ih: VISEME_PRESETS[12]!,
  ou: VISEME_PRESETS[14]!,
  ee: VISEME_PRESETS[11]!,
  oh: VISEME_PRESETS[13]!,
  blink: { 19: 1024, 20: 1024 },
  blinkLeft: { 19: 1024 },
  blinkRight: { 20: 1024 },
  happy: EXPRESSION_PRESETS.joy,
  angry: EXPRESSION_PRESETS.anger,
  sad: EXPRESSION_PRESETS.sadness,
  relaxed: scalePreset(EXPRESSION_PRESETS.joy, 0.4),
  surprised: EXPRESSION_PRESETS.surprise,
};

function scalePreset(preset: FapPreset, factor: number): FapPreset {
  return Object.fromEntries(Object.entries(preset).map(([fap, value]) => [fap, value * factor]));
}

function linear(colour: Color): [number, number, number, number] {
  return [colour.r, colour.g, colour.b, 1];
}

/** Positions of every head vertex (cm) with the rig posed by a FAP frame. */
function posedPositions(face: Mpeg4Face, preset: FapPreset): Float32Array {
  const values = addPreset(createFapValues(), preset, 1);
  constrainFaps(values, face.rig.lipClearance);
  face.rig.apply(values);
  return posedVertexPositions(face.rig);
}

async function buildAvatar(shapes: Record<string, FapPreset>, label: string): Promise<Uint8Array> {
  const face = await Mpeg4Face.create({ idle: false });
  const rig = face.rig;
  const geometry = rig.mesh.geometry;
  const neutral = posedPositions(face, {});
  const shapeNames = Object.keys(shapes);
  const offsets = shapeNames.map((name) => {
    const posed = posedPositions(face, shapes[name]!);
    return posed.map((value, i) => value - neutral[i]!);
  });
  face.rig.apply(createFapValues());
  const spineTop = rig.layout.spineTop;
  const materials = rig.mesh.material as MeshStandardMaterial[];
  const glbMaterials: GlbScene['materials'] = materials.map((material) => ({
    name: material.name,
    color: linear(material.color),
    roughness: material.roughness,
    doubleSided: material.side === 2,
  }));
  const normals = geometry.getAttribute('normal').array as Float32Array;
  const colours = geometry.getAttribute('color').array as Float32Array;
  const index = geometry.getIndex()!.array;
  // One primitive per material group, each with only the vertices it uses.
  const primitives: GlbPrimitive[] = geometry.groups.map((group) => {
    const remap = new Map<number, number>();
    const used: number[] = [];
    const indices = new Uint32Array(group.count);
    for (let i = 0; i < group.count; i++) {
      const vertex = index[group.start + i]!;
      let local = remap.get(vertex);
      if (local === undefined) {
        local = used.length;
        remap.set(vertex, local);
        used.push(vertex);
      }
      indices[i] = local;
    }
    const pick = (source: ArrayLike<number>, scale = 1, offset: readonly number[] = [0, 0, 0]): Float32Array => {
      const out = new Float32Array(used.length * 3);
      used.forEach((vertex, i) => {
        for (let k = 0; k < 3; k++) out[3 * i + k] = (source[3 * vertex + k]! - offset[k]!) * scale;
      });
      return out;
    };
    const material = materials[group.materialIndex!]!;
    return {
      positions: pick(neutral, METRES_PER_CM, spineTop),
      normals: pick(normals),
      ...(material.vertexColors ? { colors: pick(colours) } : {}),
      indices,
      material: group.materialIndex!,
      targets: offsets.map((offset) => ({ positions: pick(offset, METRES_PER_CM) })),
    };
  });
  // Eyes: eyeball and pupil meshes under LeftEye / RightEye nodes at the eyes' centres.
  const eyeMaterialIndex = glbMaterials.length;
  glbMaterials.push({ name: 'eye', color: [1, 1, 1, 1], roughness: 0.12 });
  glbMaterials.push({ name: 'pupil', color: [0.002, 0.002, 0.002, 1], roughness: 0.1 });
  const meshOf = (object: Mesh, material: number, withColours: boolean): GlbPrimitive => {
    const g = object.geometry as BufferGeometry;
    const position = g.getAttribute('position') as BufferAttribute;
    const positions = Float32Array.from(position.array as Float32Array, (value) => value * METRES_PER_CM);
    if (object.position.z !== 0)
      for (let i = 2; i < positions.length; i += 3) positions[i]! += object.position.z * METRES_PER_CM;
    const indexArray = g.getIndex()?.array ?? Uint32Array.from({ length: position.count }, (_, i) => i);
    return {
      positions,
      normals: Float32Array.from(g.getAttribute('normal').array as Float32Array),
      ...(withColours ? { colors: Float32Array.from(g.getAttribute('color').array as Float32Array) } : {}),
      indices: Uint32Array.from(indexArray),
      material,
    };
  };
  const eyes = [rig.eyes.left, rig.eyes.right];
  const meshes: GlbScene['meshes'] = [{ name: 'Face', primitives, targetNames: shapeNames }];
  for (const eye of eyes) {
    meshes.push({
      name: `${eye.pivot.name}Mesh`,
      primitives: [meshOf(eye.eyeball, eyeMaterialIndex, true), meshOf(eye.pupil, eyeMaterialIndex + 1, false)],
    });
  }
  const centre = (point: readonly number[]): [number, number, number] => [
    (point[0]! - spineTop[0]) * METRES_PER_CM,
    (point[1]! - spineTop[1]) * METRES_PER_CM,
    (point[2]! - spineTop[2]) * METRES_PER_CM,
  ];
  const scene: GlbScene = {
    materials: glbMaterials,
    meshes,
    nodes: [
      { name: 'Avatar', children: [1] },
      { name: 'Head', children: [2, 3, 4] },
      { name: 'FaceMesh', mesh: 0 },
      { name: 'LeftEye', mesh: 1, translation: centre(rig.layout.eyeCentreLeft) },
      { name: 'RightEye', mesh: 2, translation: centre(rig.layout.eyeCentreRight) },
    ],
    roots: [0],
    extras: {
      speechface: `${label}: built from the speechface default face by scripts/face/build-avatars.mjs (MediaPipe canonical face, Apache-2.0)`,
    },
  };
  face.dispose();
  return writeGlb(scene);
}

export async function buildArkitAvatar(): Promise<Uint8Array> {
  // The eye-look shapes are left out: the eyes are nodes that a binding turns as bones.
  const shapes = Object.fromEntries(
    ARKIT_BLENDSHAPES.filter((name) => !name.startsWith('eyeLook')).map((name) => [name, ARKIT_FAP_SIGNATURES[name]]),
  );
  return buildAvatar(shapes, 'ARKit-52 morph targets (eye looks as LeftEye/RightEye nodes)');
}

export async function buildVrmStyleAvatar(): Promise<Uint8Array> {
  return buildAvatar(VRM_SHAPES, 'VRM 1.0 preset names as morph targets (a plain glTF, not a VRM file)');
}
