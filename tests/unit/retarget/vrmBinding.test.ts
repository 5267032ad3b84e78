// AvatarBinding.fromVrm on real VRM files (tests/fixtures/avatars/, VRM 1.0 and 0.x) loaded by three-vrm's own
// VRMLoaderPlugin through three.js's GLTFLoader, in Node: the binding sets the expression manager and look-at, and
// vrm.update() (which resets morph weights every frame) shows them.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { VRMLoaderPlugin, type VRM } from '@pixiv/three-vrm';
import { Quaternion, Vector3, type Mesh, type Object3D } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { beforeAll, describe, expect, it, vi } from 'vitest';
import { decodeWav } from '../../../src/audio/wavFile.ts';
import { analyzeAudio } from '../../../src/inference/analyzeAudio.ts';
import type { ModelFrame } from '../../../src/inference/fapStream.ts';
import { loadModel } from '../../../src/inference/loadModel.ts';
import { VRM_FIXTURE_MORPHS } from '../../../scripts/face/vrmFixtures.ts';
import {
  AvatarBinding,
  SpeechFaceError,
  VISEME_PRESETS,
  addPreset,
  createFapMask,
  createFapValues,
  type FapMask,
} from '../fap/faceEntry.ts';
import { influence } from './avatarFixture.ts';

vi.setConfig({ testTimeout: 60_000 });

const ROOT = new URL('../../../', import.meta.url).pathname;
const FIXTURES = join(ROOT, 'tests/fixtures/avatars');

async function loadVrm(name: string): Promise<{ vrm: VRM; warnings: string[] }> {
  const warn = vi.spyOn(console, 'warn').mockImplementation(() => {});
  try {
    const bytes = readFileSync(join(FIXTURES, name));
    const loader = new GLTFLoader();
    loader.register((parser) => new VRMLoaderPlugin(parser));
    const gltf = await loader.parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '');
    return { vrm: gltf.userData.vrm as VRM, warnings: warn.mock.calls.map((call) => String(call[0])) };
  } finally {
    warn.mockRestore();
  }
}
/** One frame as an app runs it: the binding first, then the VRM. */
function step(binding: AvatarBinding, vrm: VRM, deltaTime = 1 / 60): void {
  binding.update(deltaTime);
  vrm.update(deltaTime);
}

const FILES = [
  { file: 'vrm1-face.vrm', metaVersion: '1', convention: 'vrm1' },
  { file: 'vrm0-face.vrm', metaVersion: '0', convention: 'vrm0' },
] as const;

/** The default model's frames for a GRID clip, with the mask of the FAPs it drives. */
let speech: { frames: ModelFrame[]; driven: FapMask };
beforeAll(async () => {
  const path = join(ROOT, 'public/models/default.json');
  const sidecar = JSON.parse(readFileSync(path, 'utf8')) as { modelFile: string };
  const model = await loadModel({ sidecar, onnx: readFileSync(join(path, '..', sidecar.modelFile)) });
  try {
    const { samples, sampleRateHz } = decodeWav(readFileSync(join(ROOT, 'tests/fixtures/audio/grid-s1-bbaf3s.wav')));
    const driven = createFapMask();
    for (const fap of model.sidecar.output.faps) driven[fap] = 1;
    speech = { frames: await analyzeAudio(model, samples, sampleRateHz), driven };
  } finally {
    await model.dispose();
  }
});

describe.each(FILES)('AvatarBinding.fromVrm on $file', ({ file, metaVersion, convention }) => {
  it("loads with three-vrm's VRMLoaderPlugin without a warning: meta, 19 humanoid bones, the expression presets", async () => {
    const { vrm, warnings } = await loadVrm(file);
    expect(warnings).toEqual([]);
    expect(vrm.meta.metaVersion).toBe(metaVersion);
    expect(Object.keys(vrm.humanoid.humanBones)).toHaveLength(19);
    expect(vrm.lookAt).toBeTruthy();
    for (const preset of ['aa', 'ih', 'ou', 'ee', 'oh', 'blink', 'blinkLeft', 'blinkRight', 'happy', 'sad']) {
      expect(vrm.expressionManager!.getExpression(preset), preset).not.toBeNull();
    }
    expect(AvatarBinding.fromVrm(vrm).convention).toBe(convention);
  });

  it('opens aa while the default model hears an open vowel in real speech, and every vowel is 0 at rest', async () => {
    const { vrm } = await loadVrm(file);
    const binding = AvatarBinding.fromVrm(vrm, { idle: false });
    step(binding, vrm);
    for (const preset of ['aa', 'ih', 'ou', 'ee', 'oh'] as const) {
      expect(influence(vrm.scene, VRM_FIXTURE_MORPHS[preset])).toBe(0);
    }
    const { frames, driven } = speech;
    let widest = { jaw: -Infinity, aa: 0 };
    let mostClosed = { jaw: Infinity, aa: 0 };
    for (const frame of frames) {
      binding.applyFaps({ values: frame.values, driven });
      step(binding, vrm, 0.04);
      const aa = influence(vrm.scene, VRM_FIXTURE_MORPHS.aa);
      expect(aa).toBeCloseTo(binding.weights.aa!, 6); // what three-vrm shows is what the binding set
      if (frame.values[3]! > widest.jaw) widest = { jaw: frame.values[3]!, aa };
      if (frame.values[3]! < mostClosed.jaw) mostClosed = { jaw: frame.values[3]!, aa };
    }
    console.log(
      `${file}: aa ${widest.aa.toFixed(2)} at the widest jaw (FAP 3 = ${widest.jaw.toFixed(0)}), ${mostClosed.aa.toFixed(2)} at the most closed (${mostClosed.jaw.toFixed(0)})`,
    );
    expect(widest.aa).toBeGreaterThan(0.3);
    expect(mostClosed.aa).toBeLessThan(0.1);
  });

  it('keeps its expression weights through vrm.update(), which resets morph weights written behind its back', async () => {
    const { vrm } = await loadVrm(file);
    const binding = AvatarBinding.fromVrm(vrm, { idle: false });
    binding.applyFaps(addPreset(createFapValues(), VISEME_PRESETS[10]!, 1));
    step(binding, vrm);
    expect(influence(vrm.scene, VRM_FIXTURE_MORPHS.aa)).toBeGreaterThan(0.6);
    // A morph weight written directly (what fromObject does) is gone after the VRM's own update.
    const mesh = vrm.scene.getObjectByName('Face') as Object3D;
    mesh.traverse((object) => {
      const face = object as Mesh;
      if (face.morphTargetDictionary) face.morphTargetInfluences![face.morphTargetDictionary.MTH_O!] = 1;
    });
    vrm.update(1 / 60);
    expect(influence(vrm.scene, VRM_FIXTURE_MORPHS.oh)).toBeCloseTo(binding.weights.oh!, 6); // 1 written, reset
    expect(binding.weights.oh).toBeLessThan(0.1);
    expect(influence(vrm.scene, VRM_FIXTURE_MORPHS.aa)).toBeGreaterThan(0.6);
  });

  it('blinks each eye through blinkLeft / blinkRight and shows joy as happy', async () => {
    const { vrm } = await loadVrm(file);
    const binding = AvatarBinding.fromVrm(vrm, { idle: false });
    const blink = createFapValues();
    blink[19] = blink[20] = 824;
    blink[21] = blink[22] = 200;
    binding.applyFaps(blink);
    binding.setExpression('joy', 1, 0);
    step(binding, vrm);
    expect(influence(vrm.scene, VRM_FIXTURE_MORPHS.blinkLeft)).toBeCloseTo(1, 3);
    expect(influence(vrm.scene, VRM_FIXTURE_MORPHS.blinkRight)).toBeCloseTo(1, 3);
    expect(influence(vrm.scene, VRM_FIXTURE_MORPHS.blink)).toBe(0);
    expect(influence(vrm.scene, VRM_FIXTURE_MORPHS.happy)).toBeCloseTo(1, 5);
    binding.dispose();
    vrm.update(1 / 60);
    expect(influence(vrm.scene, VRM_FIXTURE_MORPHS.happy)).toBe(0);
  });

  it("turns the eyes through vrm.lookAt towards the avatar's own left for positive FAP yaw, leaving the humanoid bones to it", async () => {
    const { vrm } = await loadVrm(file);
    const binding = AvatarBinding.fromVrm(vrm); // idle on: blinks, saccades and head motion
    const bones = ['hips', 'spine', 'chest', 'neck', 'head', 'leftUpperArm'] as const;
    const rest = bones.map((bone) => vrm.humanoid.getRawBoneNode(bone)!.quaternion.clone());
    const gaze = createFapValues();
    gaze[23] = gaze[24] = 20_000; // 0.2 rad = 11.46° to the left
    gaze[48] = gaze[49] = gaze[50] = 20_000; // head pitch, yaw, roll: not the binding's to show on a VRM
    binding.applyFaps(gaze);
    for (let i = 0; i < 30; i++) step(binding, vrm);
    expect(vrm.lookAt!.yaw).toBeCloseTo((0.2 * 180) / Math.PI, 0); // idle saccades add up to a few degrees
    bones.forEach((bone, i) => {
      expect(vrm.humanoid.getRawBoneNode(bone)!.quaternion.angleTo(rest[i]!), bone).toBeLessThan(1e-9);
    });
    vrm.scene.updateMatrixWorld(true);
    // The avatar's left: +x for VRM 1.0 (faces +z), -x for VRM 0.x (faces -z).
    const left = metaVersion === '1' ? 1 : -1;
    const forward = metaVersion === '1' ? 1 : -1;
    const eye = new Vector3(0, 0, forward).transformDirection(vrm.humanoid.getRawBoneNode('leftEye')!.matrixWorld);
    expect(eye.x * left).toBeGreaterThan(Math.sin(0.15)); // the fixture's range maps are 1:1; saccades add a little
    expect(eye.x * left).toBeLessThan(Math.sin(0.25));
    binding.dispose();
    expect(vrm.lookAt!.yaw).toBe(0);
  });
});

describe('AvatarBinding.fromVrm refusals', () => {
  it('rejects something that is not a three-vrm VRM with INVALID_FACE_OPTIONS naming the plugin', async () => {
    const { vrm } = await loadVrm('vrm1-face.vrm');
    for (const bad of [null, {}, vrm.scene, { scene: vrm.scene, expressionManager: {} }]) {
      expect(() => AvatarBinding.fromVrm(bad as unknown as VRM)).toThrow(SpeechFaceError);
      expect(() => AvatarBinding.fromVrm(bad as unknown as VRM)).toThrow(/INVALID_FACE_OPTIONS.*VRMLoaderPlugin/);
    }
    expect(() => AvatarBinding.fromVrm(vrm, { lookAt: 'yes' as unknown as boolean })).toThrow(/lookAt/);
  });

  it('rejects a VRM whose expression manager has none of the presets with NO_MORPH_TARGETS', async () => {
    const { vrm } = await loadVrm('vrm1-face.vrm');
    for (const expression of vrm.expressionManager!.expressions)
      vrm.expressionManager!.unregisterExpression(expression);
    expect(() => AvatarBinding.fromVrm(vrm)).toThrow(/NO_MORPH_TARGETS/);
  });
});

it('leaves the rest rotation of a raw bone unchanged without a look-at (lookAt: false)', async () => {
  const { vrm } = await loadVrm('vrm1-face.vrm');
  const binding = AvatarBinding.fromVrm(vrm, { idle: false, lookAt: false });
  const eye = vrm.humanoid.getRawBoneNode('leftEye')!;
  const rest = eye.quaternion.clone();
  const gaze = createFapValues();
  gaze[23] = 20_000;
  binding.applyFaps(gaze);
  step(binding, vrm);
  expect(vrm.lookAt!.yaw).toBe(0);
  expect(eye.quaternion.angleTo(rest)).toBeLessThan(1e-9);
  expect(new Quaternion().angleTo(rest)).toBeLessThan(1e-9);
});

it('src/ never imports @pixiv/three-vrm (an optional peer: the VRM is taken duck-typed)', () => {
  const files = readdirSync(join(ROOT, 'src'), { recursive: true, encoding: 'utf8' }).filter((f) => f.endsWith('.ts'));
  expect(files.length).toBeGreaterThan(20);
  for (const file of files) {
    const text = readFileSync(join(ROOT, 'src', file), 'utf8');
    expect(/(from|import\()\s*['"]@pixiv\/three-vrm/.test(text), file).toBe(false);
  }
});
