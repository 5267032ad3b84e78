// The avatar fixtures in tests/fixtures/avatars/ are what scripts/face/build-vrm-fixtures.mjs writes now, and the
// Ready Player Me-style one (ARKit-52 plus the Oculus visemes on one head) is driven without opening its mouth twice.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Mesh, Object3D } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { describe, expect, it } from 'vitest';
import { AVATAR_FIXTURES } from '../../../scripts/face/vrmFixtures.ts';
import { AvatarBinding, OCULUS_VISEMES, VISEME_PRESETS, addPreset, createFapValues } from '../fap/faceEntry.ts';

const FIXTURES = new URL('../../../tests/fixtures/avatars/', import.meta.url).pathname;

async function loadRpm(): Promise<Object3D> {
  const bytes = readFileSync(join(FIXTURES, 'arkit-visemes-face.glb'));
  const gltf = await new GLTFLoader().parseAsync(
    bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength),
    '',
  );
  return gltf.scene;
}

/** A morph target's influence on one mesh, by name. */
function influence(root: Object3D, meshName: string, morphName: string): number {
  const mesh = root.getObjectByName(meshName) as Mesh;
  return mesh.morphTargetInfluences![mesh.morphTargetDictionary![morphName]!]!;
}

function visemeFrame(viseme: number): Float32Array {
  return addPreset(createFapValues(), VISEME_PRESETS[viseme]!, 1);
}

/** The ARKit shapes that open or shape the mouth for speech (held at 0 while visemes speak). */
const ARTICULATION = ['jawOpen', 'mouthClose', 'mouthFunnel', 'mouthPucker', 'mouthLowerDownLeft', 'mouthUpperUpLeft'];

describe('the avatar fixtures', () => {
  it.each(Object.keys(AVATAR_FIXTURES))('%s is what scripts/face/build-vrm-fixtures.mjs writes now', (name) => {
    const committed = readFileSync(join(FIXTURES, name));
    const built = AVATAR_FIXTURES[name]!();
    expect(committed.length, 'run `node scripts/face/build-vrm-fixtures.mjs`').toBe(built.length);
    expect(Buffer.compare(committed, Buffer.from(built)), 'run `node scripts/face/build-vrm-fixtures.mjs`').toBe(0);
  });
});

describe('an avatar with ARKit-52 and Oculus viseme morphs (Ready Player Me, Avaturn)', () => {
  it('is detected as ARKit with the visemes showing the speech', async () => {
    const root = await loadRpm();
    const binding = AvatarBinding.fromObject(root, { idle: false });
    expect(binding.convention).toBe('arkit');
    expect(binding.mouth).toBe('visemes');
  });

  it('opens the mouth for aa on viseme_aa of head and teeth only, with jawOpen and the lip shapes at 0', async () => {
    const root = await loadRpm();
    const binding = AvatarBinding.fromObject(root, { idle: false });
    binding.applyFaps(visemeFrame(10));
    binding.update(0);
    for (const mesh of ['Wolf3D_Head', 'Wolf3D_Teeth']) {
      expect(influence(root, mesh, 'viseme_aa'), mesh).toBeGreaterThan(0.6);
      expect(influence(root, mesh, 'jawOpen'), mesh).toBe(0);
    }
    for (const shape of ARTICULATION) expect(influence(root, 'Wolf3D_Head', shape), shape).toBe(0);
    binding.applyFaps(visemeFrame(1));
    binding.update(0);
    const visemes = OCULUS_VISEMES.map((name) => `viseme_${name}`);
    const strongest = visemes.reduce((a, b) =>
      influence(root, 'Wolf3D_Head', a) >= influence(root, 'Wolf3D_Head', b) ? a : b,
    );
    expect(strongest).toBe('viseme_PP');
  });

  it('blinks and smiles on the ARKit shapes while the visemes speak', async () => {
    const root = await loadRpm();
    const binding = AvatarBinding.fromObject(root, { idle: false });
    const frame = visemeFrame(10);
    frame[19] = frame[20] = 824;
    frame[21] = frame[22] = 200;
    binding.applyFaps(frame);
    binding.update(0);
    expect(influence(root, 'Wolf3D_Head', 'eyeBlinkLeft')).toBeGreaterThan(0.95);
    expect(influence(root, 'Wolf3D_Head', 'eyeBlinkRight')).toBeGreaterThan(0.95);
    binding.applyFaps(visemeFrame(10));
    binding.setExpression('joy', 1, 0);
    binding.update(0);
    expect(influence(root, 'Wolf3D_Head', 'viseme_aa')).toBeGreaterThan(0.5);
    expect(influence(root, 'Wolf3D_Head', 'mouthSmileLeft')).toBeGreaterThan(0.3);
    expect(influence(root, 'Wolf3D_Head', 'mouthSmileRight')).toBeGreaterThan(0.3);
    expect(influence(root, 'Wolf3D_Head', 'jawOpen')).toBe(0);
  });

  it("with mouth: 'arkit' speaks on jawOpen and leaves every viseme untouched", async () => {
    const root = await loadRpm();
    const binding = AvatarBinding.fromObject(root, { idle: false, mouth: 'arkit' });
    expect(binding.mouth).toBe('arkit');
    binding.applyFaps(visemeFrame(10));
    binding.update(0);
    expect(influence(root, 'Wolf3D_Head', 'jawOpen')).toBeGreaterThan(0.6);
    for (const name of OCULUS_VISEMES) expect(influence(root, 'Wolf3D_Head', `viseme_${name}`), name).toBe(0);
  });

  it("refuses mouth: 'visemes' on an ARKit avatar without the visemes, naming the missing ones and the fix", async () => {
    const arkitOnly = await loadRpm();
    arkitOnly.traverse((object) => {
      const mesh = object as Mesh;
      if (!mesh.morphTargetDictionary) return;
      for (const name of Object.keys(mesh.morphTargetDictionary)) {
        if (name.startsWith('viseme_')) delete mesh.morphTargetDictionary[name];
      }
    });
    expect(AvatarBinding.fromObject(arkitOnly).mouth).toBe('arkit');
    expect(() => AvatarBinding.fromObject(arkitOnly, { mouth: 'visemes' })).toThrow(
      /INVALID_FACE_OPTIONS.*viseme_PP.*morphTargetNames/,
    );
  });
});
