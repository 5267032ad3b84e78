// Small glTF avatars built in the tests: a box "head" with one morph target per given name (each moves one
// vertex, so influences are easy to read back), inside Head / LeftEye / RightEye nodes, written as GLB and
// loaded back through three.js's GLTFLoader exactly as a user's avatar would be.

import type { Mesh, Object3D } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { writeGlb } from '../../../scripts/face/glbWriter.ts';

export async function loadTestAvatar(
  morphNames: readonly string[],
  options: { eyes?: boolean } = {},
): Promise<Object3D> {
  const positions = new Float32Array([
    -1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1,
  ]);
  const indices = new Uint32Array([
    0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5,
  ]);
  const targets = morphNames.map((_, i) => {
    const offsets = new Float32Array(positions.length);
    offsets[3 * (i % 8) + 1] = 0.1;
    return { positions: offsets };
  });
  const eyes = options.eyes ?? true;
  const glb = writeGlb({
    materials: [{ name: 'skin', color: [0.8, 0.6, 0.5, 1], roughness: 0.6 }],
    meshes: [
      { name: 'HeadMesh', primitives: [{ positions, indices, material: 0, targets }], targetNames: [...morphNames] },
    ],
    nodes: [
      { name: 'Armature', children: eyes ? [1] : [1] },
      { name: 'Head', children: eyes ? [2, 3, 4] : [2], translation: [0, 1.6, 0] },
      { name: 'Face', mesh: 0 },
      ...(eyes
        ? [
            { name: 'LeftEye', translation: [0.03, 0.05, 0.08] as [number, number, number] },
            { name: 'RightEye', translation: [-0.03, 0.05, 0.08] as [number, number, number] },
          ]
        : []),
    ],
    roots: [0],
  });
  const gltf = await new GLTFLoader().parseAsync(glb.buffer as ArrayBuffer, '');
  return gltf.scene;
}

/** The influence of the morph target `name` (the last mesh that has one), as three.js renders it; NaN if none. */
export function influence(root: Object3D, name: string): number {
  let value = Number.NaN;
  root.traverse((object) => {
    const mesh = object as Mesh;
    const index = mesh.morphTargetDictionary?.[name];
    if (index !== undefined) value = mesh.morphTargetInfluences![index]!;
  });
  return value;
}
