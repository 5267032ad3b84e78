// How <speech-face> binds a loaded avatar (src/element/avatarGltf.ts), on the committed VRM fixtures read by three.js's
// GLTFLoader in Node: with three-vrm's VRMLoaderPlugin (as a page gives it in gltfLoaderPlugins) through the VRM's
// expression manager, updated binding-then-VRM; without it, the typed error naming the plugin.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { VRMLoaderPlugin } from '@pixiv/three-vrm';
import type { Mesh, Object3D } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { describe, expect, it, vi } from 'vitest';
import { bindGltfAvatar, isVrmGltf, type GltfLoaderPluginFactory } from '../../../src/element/avatarGltf.ts';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { VRM_FIXTURE_MORPHS } from '../../../scripts/face/vrmFixtures.ts';

vi.setConfig({ testTimeout: 30_000 });

const FIXTURES = new URL('../../fixtures/avatars/', import.meta.url).pathname;

async function parse(file: string, plugins: GltfLoaderPluginFactory[] = []) {
  const bytes = readFileSync(join(FIXTURES, file));
  const loader = new GLTFLoader();
  for (const plugin of plugins) loader.register(plugin);
  const warn = vi.spyOn(console, 'warn').mockImplementation(() => {});
  try {
    return await loader.parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '');
  } finally {
    warn.mockRestore();
  }
}

const VRM_PLUGIN: GltfLoaderPluginFactory = (parser) => new VRMLoaderPlugin(parser);

/** The influence of the morph target named `name` on the first mesh that has it. */
function morphWeight(root: Object3D, name: string): number {
  let weight: number | undefined;
  root.traverse((object) => {
    const mesh = object as Mesh;
    const index = mesh.morphTargetDictionary?.[name];
    if (weight === undefined && index !== undefined) weight = mesh.morphTargetInfluences![index];
  });
  if (weight === undefined) throw new Error(`no morph target ${name}`);
  return weight;
}

describe('bindGltfAvatar', () => {
  it.each(['vrm1-face.vrm', 'vrm0-face.vrm'])(
    'binds %s read by the VRMLoaderPlugin through its expression manager',
    async (file) => {
      const gltf = await parse(file, [VRM_PLUGIN]);
      const bound = bindGltfAvatar(gltf, file, false);
      expect(bound.vrm).toBe(gltf.userData.vrm);
      expect(bound.root).toBe(gltf.userData.vrm.scene);
      expect(bound.binding.convention).toBe(file.startsWith('vrm0') ? 'vrm0' : 'vrm1');
    },
  );

  it("shows the binding's expression on the VRM's own morphs after one update (binding, then vrm.update)", async () => {
    const gltf = await parse('vrm1-face.vrm', [VRM_PLUGIN]);
    const bound = bindGltfAvatar(gltf, 'vrm1-face.vrm', false);
    bound.binding.setExpression('joy', 1, 0);
    bound.update(1 / 60);
    expect(morphWeight(bound.root, VRM_FIXTURE_MORPHS.happy)).toBeGreaterThan(0.5);
    expect(morphWeight(bound.root, VRM_FIXTURE_MORPHS.sad)).toBeCloseTo(0, 6);
  });

  it('calls vrm.update after the binding has set the expressions, with the same deltaTime', async () => {
    const gltf = await parse('vrm1-face.vrm', [VRM_PLUGIN]);
    const bound = bindGltfAvatar(gltf, 'vrm1-face.vrm', false);
    const calls: string[] = [];
    const bindingUpdate = vi.spyOn(bound.binding, 'update').mockImplementation(() => void calls.push('binding'));
    const vrmUpdate = vi.spyOn(bound.vrm!, 'update').mockImplementation((dt) => void calls.push(`vrm ${dt}`));
    bound.update(0.02);
    expect(calls).toEqual(['binding', 'vrm 0.02']);
    expect(bindingUpdate).toHaveBeenCalledWith(0.02);
    vrmUpdate.mockRestore();
  });

  it('rejects a VRM read without the plugin with NO_MORPH_TARGETS naming VRMLoaderPlugin and gltfLoaderPlugins', async () => {
    const gltf = await parse('vrm1-face.vrm');
    expect(gltf.userData.vrm).toBeUndefined();
    expect(isVrmGltf(gltf)).toBe(true);
    let error: unknown;
    try {
      bindGltfAvatar(gltf, 'x.vrm', true);
    } catch (thrown) {
      error = thrown;
    }
    expect(isSpeechFaceError(error, 'NO_MORPH_TARGETS')).toBe(true);
    expect((error as Error).message).toContain('x.vrm');
    expect((error as Error).message).toContain('gltfLoaderPlugins: [(parser) => new VRMLoaderPlugin(parser)]');
  });

  it('binds a plain glTF by its morph names, with no VRM to update', async () => {
    const gltf = await parse('arkit-visemes-face.glb', [VRM_PLUGIN]);
    expect(isVrmGltf(gltf)).toBe(false);
    const bound = bindGltfAvatar(gltf, 'arkit-visemes-face.glb', false);
    expect(bound.vrm).toBeUndefined();
    expect(bound.root).toBe(gltf.scene);
    bound.update(1 / 60);
  });
});
