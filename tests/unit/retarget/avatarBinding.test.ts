import { Quaternion, Vector3 } from 'three';
import { describe, expect, it } from 'vitest';
import {
  ARKIT_BLENDSHAPES,
  ARKIT_FAP_SIGNATURES,
  AvatarBinding,
  SpeechFaceError,
  VISEME_PRESETS,
  VRM1_PRESETS,
  addPreset,
  createFapValues,
  detectConvention,
} from '../fap/faceEntry.ts';
import { influence, loadTestAvatar } from './avatarFixture.ts';

function visemeFrame(viseme: number): Float32Array {
  return addPreset(createFapValues(), VISEME_PRESETS[viseme]!, 1);
}

const VRM1_MORPHS = VRM1_PRESETS.filter((name) => !name.startsWith('look'));

describe('name conventions', () => {
  it('detects ARKit, VRM 1.0, VRM 0.x and Oculus names, ARKit first for Ready Player Me (ARKit + visemes)', () => {
    expect(detectConvention(ARKIT_BLENDSHAPES).convention).toBe('arkit');
    expect(detectConvention(['aa', 'ih', 'ou', 'ee', 'oh', 'blink', 'blinkLeft']).convention).toBe('vrm1');
    expect(detectConvention(['a', 'i', 'u', 'e', 'o', 'blink_l', 'joy']).convention).toBe('vrm0');
    expect(detectConvention(['Fcl_MTH_A', 'Fcl_MTH_I', 'Fcl_EYE_Close']).convention).toBe('vrm0');
    expect(detectConvention(['viseme_sil', 'viseme_PP', 'viseme_aa', 'viseme_O']).convention).toBe('oculus');
    const readyPlayerMe = [...ARKIT_BLENDSHAPES, 'viseme_sil', 'viseme_PP', 'viseme_aa'];
    expect(detectConvention(readyPlayerMe).convention).toBe('arkit');
    expect(detectConvention(['Wolf3D_Head.jawOpen', 'eyeBlink_L', 'eyeBlink_R']).matches.arkit).toBe(3);
    expect(detectConvention(['Key 1', 'Key 2']).convention).toBeNull();
  });
});

describe('retargeting the same FAPs to an ARKit avatar and a VRM avatar', () => {
  it('opens the jaw of both for the open vowel aa', async () => {
    const arkitRoot = await loadTestAvatar(ARKIT_BLENDSHAPES);
    const vrmRoot = await loadTestAvatar(VRM1_MORPHS);
    const arkit = AvatarBinding.fromObject(arkitRoot, { idle: false });
    const vrm = AvatarBinding.fromObject(vrmRoot, { idle: false });
    expect(arkit.convention).toBe('arkit');
    expect(vrm.convention).toBe('vrm1');
    for (const binding of [arkit, vrm]) {
      binding.applyFaps(visemeFrame(10));
      binding.update(0);
    }
    expect(influence(arkitRoot, 'jawOpen')).toBeGreaterThan(0.6);
    expect(influence(vrmRoot, 'aa')).toBeGreaterThan(0.6);
    expect(influence(vrmRoot, 'ou')).toBeLessThan(0.2);
    // And rounds the lips for ou.
    for (const binding of [arkit, vrm]) {
      binding.applyFaps(visemeFrame(14));
      binding.update(0);
    }
    expect(influence(arkitRoot, 'mouthPucker') + influence(arkitRoot, 'mouthFunnel')).toBeGreaterThan(0.5);
    expect(influence(vrmRoot, 'ou')).toBeGreaterThan(0.6);
    expect(influence(vrmRoot, 'aa')).toBeLessThan(0.2);
  });

  it("closes both avatars' eyes for a blink and leaves them open at neutral", async () => {
    const arkitRoot = await loadTestAvatar(ARKIT_BLENDSHAPES);
    const vrmRoot = await loadTestAvatar(VRM1_MORPHS);
    const arkit = AvatarBinding.fromObject(arkitRoot, { idle: false });
    const vrm = AvatarBinding.fromObject(vrmRoot, { idle: false });
    const blink = createFapValues();
    blink[19] = blink[20] = 824;
    blink[21] = blink[22] = 200;
    for (const binding of [arkit, vrm]) {
      binding.applyFaps(createFapValues());
      binding.update(0);
    }
    expect(influence(arkitRoot, 'eyeBlinkLeft')).toBeLessThan(1e-6);
    expect(influence(vrmRoot, 'blinkLeft')).toBeLessThan(1e-6);
    for (const binding of [arkit, vrm]) {
      binding.applyFaps(blink);
      binding.update(0);
    }
    expect(influence(arkitRoot, 'eyeBlinkLeft')).toBeGreaterThan(0.95);
    expect(influence(arkitRoot, 'eyeBlinkRight')).toBeGreaterThan(0.95);
    expect(influence(vrmRoot, 'blinkLeft')).toBeCloseTo(1, 3);
    expect(influence(vrmRoot, 'blinkRight')).toBeCloseTo(1, 3);
  });

  it('recovers a known mix of ARKit shapes from its FAP frame by bounded least squares', async () => {
    const root = await loadTestAvatar(ARKIT_BLENDSHAPES);
    const binding = AvatarBinding.fromObject(root, { idle: false });
    const faps = createFapValues();
    addPreset(faps, ARKIT_FAP_SIGNATURES.jawOpen, 0.5);
    addPreset(faps, ARKIT_FAP_SIGNATURES.mouthSmileLeft, 0.7);
    addPreset(faps, ARKIT_FAP_SIGNATURES.browInnerUp, 0.4);
    addPreset(faps, ARKIT_FAP_SIGNATURES.eyeWideRight, 0.6);
    binding.applyFaps(faps);
    binding.update(0);
    // The mouth shapes are nearly collinear, so the mix is not unique: the solver must find the dominant shapes
    // and reproduce the frame, not necessarily the same weights.
    expect(binding.weights.jawOpen).toBeGreaterThan(0.4);
    expect(binding.weights.jawOpen).toBeLessThan(0.6);
    expect(binding.weights.mouthSmileLeft).toBeGreaterThan(0.5);
    expect(binding.weights.mouthSmileRight).toBeLessThan(0.15);
    expect(binding.weights.browInnerUp).toBeCloseTo(0.4, 1);
    expect(binding.weights.eyeWideRight).toBeCloseTo(0.6, 1);
    const rebuilt = createFapValues();
    for (const [shape, weight] of Object.entries(binding.weights)) {
      addPreset(rebuilt, ARKIT_FAP_SIGNATURES[shape as keyof typeof ARKIT_FAP_SIGNATURES], weight);
    }
    let squared = 0;
    const mouth = [3, 4, 5, 6, 8, 10, 12, 51, 52, 53, 55, 57, 59];
    for (const fap of mouth) squared += (rebuilt[fap]! - binding.faps[fap]!) ** 2;
    expect(Math.sqrt(squared / mouth.length)).toBeLessThan(40); // FAP units, against frame values of up to 600
    for (const value of Object.values(binding.weights)) {
      expect(value).toBeGreaterThanOrEqual(0);
      expect(value).toBeLessThanOrEqual(1);
    }
  });

  it('shows a FAP 2 smile as VRM happy and as ARKit mouthSmile while the jaw talks', async () => {
    const arkitRoot = await loadTestAvatar(ARKIT_BLENDSHAPES);
    const vrmRoot = await loadTestAvatar(VRM1_MORPHS);
    const arkit = AvatarBinding.fromObject(arkitRoot, { idle: false });
    const vrm = AvatarBinding.fromObject(vrmRoot, { idle: false });
    for (const binding of [arkit, vrm]) {
      binding.setExpression('joy', 1, 0);
      binding.applyFaps(visemeFrame(10));
      binding.update(0);
    }
    expect(influence(vrmRoot, 'happy')).toBeCloseTo(1, 5);
    expect(influence(vrmRoot, 'aa')).toBeGreaterThan(0.6);
    expect(influence(arkitRoot, 'mouthSmileLeft')).toBeGreaterThan(0.4);
    expect(influence(arkitRoot, 'jawOpen')).toBeGreaterThan(0.6);
  });

  it("turns head and eye bones where the avatar has them, toward the face's own left for positive yaw", async () => {
    const root = await loadTestAvatar(ARKIT_BLENDSHAPES);
    const binding = AvatarBinding.fromObject(root, { idle: false });
    const faps = createFapValues();
    faps[49] = 20_000;
    faps[23] = faps[24] = 20_000;
    binding.applyFaps(faps);
    binding.update(0);
    const head = root.getObjectByName('Head')!;
    const forward = new Vector3(0, 0, 1).applyQuaternion(head.quaternion);
    expect(forward.x).toBeCloseTo(Math.sin(0.2), 4);
    root.updateMatrixWorld(true);
    const eyeForward = new Vector3(0, 0, 1).transformDirection(root.getObjectByName('LeftEye')!.matrixWorld);
    expect(eyeForward.x).toBeCloseTo(Math.sin(0.4), 4); // head yaw + eye yaw in the head
    expect(binding.weights.eyeLookOutLeft).toBe(0); // bones carry the gaze, not the look shapes
    binding.dispose();
    expect(head.quaternion.angleTo(new Quaternion())).toBeCloseTo(0, 6); // back to its rest pose
  });

  it('uses morphTargetNames to bind differently named targets, and rejects an avatar without known names', async () => {
    const root = await loadTestAvatar(['MouthOpenCustom', 'EyesShutLeft', 'EyesShutRight']);
    expect(() => AvatarBinding.fromObject(root)).toThrow(SpeechFaceError);
    expect(() => AvatarBinding.fromObject(root)).toThrow(/NO_MORPH_TARGETS/);
    const binding = AvatarBinding.fromObject(root, {
      idle: false,
      morphTargetNames: { jawOpen: 'MouthOpenCustom', eyeBlinkLeft: 'EyesShutLeft', eyeBlinkRight: 'EyesShutRight' },
    });
    expect(binding.convention).toBe('arkit');
    binding.applyFaps(visemeFrame(10));
    binding.update(0);
    expect(influence(root, 'MouthOpenCustom')).toBeGreaterThan(0.6);
  });

  it('drives Oculus visemes: PP for a pressed-lips frame, aa for an open one, silence at rest', async () => {
    const names = ['sil', 'PP', 'FF', 'TH', 'DD', 'kk', 'CH', 'SS', 'nn', 'RR', 'aa', 'E', 'I', 'O', 'U'].map(
      (n) => `viseme_${n}`,
    );
    const root = await loadTestAvatar(names);
    const binding = AvatarBinding.fromObject(root, { idle: false });
    expect(binding.convention).toBe('oculus');
    binding.update(0);
    expect(influence(root, 'viseme_sil')).toBeCloseTo(1, 3);
    for (const [viseme, name] of [
      [10, 'viseme_aa'],
      [1, 'viseme_PP'],
      [14, 'viseme_U'],
    ] as const) {
      binding.applyFaps(visemeFrame(viseme));
      binding.update(0);
      const best = names.reduce((a, b) => (influence(root, a) >= influence(root, b) ? a : b));
      expect(best, `viseme ${viseme}`).toBe(name);
    }
  });

  it("keeps the lips from crossing with the avatar's own lip clearance (default: MPEG-4 lips that touch)", async () => {
    const root = await loadTestAvatar(ARKIT_BLENDSHAPES);
    const parted = AvatarBinding.fromObject(root, {
      idle: false,
      lipClearance: { innerGap: 200, upperCompression: 240, lowerCompression: 300 },
    });
    const touching = AvatarBinding.fromObject(root, { idle: false });
    const pressed = createFapValues();
    pressed[4] = 150; // upper lip down
    pressed[5] = 150; // lower lip up
    for (const binding of [parted, touching]) {
      binding.applyFaps(pressed);
      binding.update(0);
    }
    expect(parted.faps[4]! + parted.faps[5]!).toBeCloseTo(200, 3);
    expect(touching.faps[4]! + touching.faps[5]!).toBeCloseTo(0, 3);
  });
});
