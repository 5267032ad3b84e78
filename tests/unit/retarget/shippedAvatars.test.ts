import { readFileSync } from 'node:fs';
import { Box3, Vector3, type Mesh, type Object3D } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { describe, expect, it } from 'vitest';
import { AvatarBinding, VISEME_PRESETS, addPreset, createFapValues } from '../fap/faceEntry.ts';

// The avatars in public/avatars/ (built by scripts/face/build-avatars.mjs), loaded as a user would load them.
async function load(name: string): Promise<Object3D> {
  const bytes = readFileSync(new URL(`../../../public/avatars/${name}`, import.meta.url));
  const gltf = await new GLTFLoader().parseAsync(
    bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength),
    '',
  );
  return gltf.scene;
}

/** Lowest y of the face mesh's vertices below the mouth (the chin), metres, with morphs applied on the CPU. */
function chinY(root: Object3D): number {
  let lowest = Infinity;
  const v = new Vector3();
  root.traverse((object) => {
    const mesh = object as Mesh;
    if (!mesh.isMesh || !mesh.morphTargetDictionary || mesh.material === undefined) return;
    if ((mesh.material as { name?: string }).name !== 'skin') return;
    const count = mesh.geometry.getAttribute('position').count;
    for (let i = 0; i < count; i++) {
      mesh.getVertexPosition(i, v);
      if (v.z > 0.07 && Math.abs(v.x) < 0.01) lowest = Math.min(lowest, v.y); // in front of the neck
    }
  });
  return lowest;
}

describe('the shipped test avatars', () => {
  it('are detected as ARKit and VRM-style, and the same FAP frame opens both jaws', async () => {
    const arkitRoot = await load('arkit-face.glb');
    const vrmRoot = await load('vrm-face.glb');
    const size = new Box3().setFromObject(arkitRoot).getSize(new Vector3());
    expect(size.y).toBeGreaterThan(0.2); // metres: a head with neck and shoulders
    expect(size.y).toBeLessThan(0.6);
    const arkit = AvatarBinding.fromObject(arkitRoot, { idle: false });
    const vrm = AvatarBinding.fromObject(vrmRoot, { idle: false });
    expect(arkit.convention).toBe('arkit');
    expect(vrm.convention).toBe('vrm1');
    const restArkit = chinY(arkitRoot);
    const restVrm = chinY(vrmRoot);
    const aa = addPreset(createFapValues(), VISEME_PRESETS[10]!, 1);
    for (const binding of [arkit, vrm]) {
      binding.applyFaps(aa);
      binding.update(0);
    }
    // The viseme preset lowers the chin by FAP3 × MNS0 / 1024 ≈ 1.7 cm on the default face; both avatars open
    // by well over a centimetre.
    expect(restArkit - chinY(arkitRoot)).toBeGreaterThan(0.01);
    expect(restVrm - chinY(vrmRoot)).toBeGreaterThan(0.01);
  });
});
