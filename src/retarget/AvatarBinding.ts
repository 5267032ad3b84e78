// Drives any glTF avatar with morph targets (ARKit-52, VRM 1.0 / 0.x presets, Oculus visemes) and, where
// present, head, jaw and eye bones, from the same FAP frames as the default face.

import { Euler, Matrix4, Quaternion, Vector3, type Mesh, type Object3D } from 'three';
import { EXPRESSIONS, type ExpressionName } from '../fap/expressions.ts';
import { SpeechFaceError } from '../errors.ts';
import { createFapValues, type FapValues } from '../fap/fapFrame.ts';
import { FapLayers, checkFapValues } from '../fap/fapLayers.ts';
import { constrainFaps } from '../fap/fapLimits.ts';
import { validateIdleOptions, type IdleOptions } from '../fap/idleBehaviour.ts';
import { visemeId, type VisemeName } from '../fap/visemes.ts';
import { FapToArkit } from './fapToArkit.ts';
import { FapToVisemes } from './fapToVisemes.ts';
import {
  AVATAR_CONVENTIONS,
  OCULUS_VISEMES,
  conventionNames,
  detectConvention,
  normalizeMorphName,
  type AvatarConvention,
} from './nameConventions.ts';

export interface AvatarBindingOptions {
  /** 'auto' (default) detects the convention from the morph-target names. */
  convention?: 'auto' | AvatarConvention;
  /** Standard name (e.g. 'jawOpen', 'aa', 'PP') → this avatar's morph-target name, where they differ. */
  morphTargetNames?: Record<string, string>;
  /** Bones by name or object; by default found by name (head, jaw, left/right eye). `null` skips one. */
  bones?: {
    head?: string | Object3D | null;
    jaw?: string | Object3D | null;
    leftEye?: string | Object3D | null;
    rightEye?: string | Object3D | null;
  };
  /** Idle life, as for the default face (default true). */
  idle?: boolean | IdleOptions;
  /**
   * Which way the avatar faces in its own space: '+z' (glTF, VRM 1.0; default) or '-z' (VRM 0.x). Decides what
   * "left" means for the bones.
   */
  facing?: '+z' | '-z';
  /** Jaw rotation per unit of FAP 3, rad per 1024 (default 0.2: FAP3 = 1024 opens the jaw bone 11.5°). */
  jawRadiansPer1024?: number;
}

interface MorphBinding {
  mesh: Mesh;
  index: number;
}

type BoneName = 'head' | 'jaw' | 'leftEye' | 'rightEye';

interface BoneBinding {
  bone: Object3D;
  rest: Quaternion;
  /** Rotation of the bone's parent at rest, relative to the binding's root. */
  parentRest: Quaternion;
}

const BONE_PATTERNS: Record<BoneName, RegExp> = {
  head: /^(?!.*(top|end|neck)).*head/i,
  jaw: /jaw/i,
  leftEye: /(left.*eye|eye.*(left|[._]l$))/i,
  rightEye: /(right.*eye|eye.*(right|[._]r$))/i,
};

/** 1e-5 rad per unit of the rotation FAPs. */
const ANGLE_UNIT_RAD = 1e-5;

type Lifecycle = 'ready' | 'disposed';

export class AvatarBinding {
  readonly convention: AvatarConvention;
  /** The last weights set, by standard name. */
  readonly weights: Record<string, number> = {};
  /** The composed FAP frame of the last `update`. */
  readonly faps: FapValues = createFapValues();
  private readonly morphs = new Map<string, MorphBinding[]>();
  private readonly bones: Partial<Record<BoneName, BoneBinding>> = {};
  private readonly layers: FapLayers;
  private readonly arkit = new FapToArkit();
  private readonly oculus = new FapToVisemes(OCULUS_VISEMES.map((_, i) => i).slice(1));
  private readonly vowels = new FapToVisemes([10, 11, 12, 13, 14]);
  private readonly facingSign: 1 | -1;
  private readonly jawRadiansPer1024: number;
  private state: Lifecycle = 'ready';

  /** Binds an avatar (a glTF scene or any Object3D with morph-target meshes). */
  static fromObject(root: Object3D, options: AvatarBindingOptions = {}): AvatarBinding {
    return new AvatarBinding(root, options);
  }

  private constructor(
    readonly root: Object3D,
    options: AvatarBindingOptions,
  ) {
    const convention = options.convention ?? 'auto';
    if (convention !== 'auto' && !(AVATAR_CONVENTIONS as readonly string[]).includes(convention)) {
      throw new SpeechFaceError(
        'INVALID_FACE_OPTIONS',
        `convention must be 'auto' or one of ${AVATAR_CONVENTIONS.join(', ')}, got ${String(convention)}`,
      );
    }
    const facing = options.facing ?? '+z';
    if (facing !== '+z' && facing !== '-z')
      throw new SpeechFaceError('INVALID_FACE_OPTIONS', `facing must be '+z' or '-z', got ${String(facing)}`);
    this.facingSign = facing === '+z' ? 1 : -1;
    this.jawRadiansPer1024 = options.jawRadiansPer1024 ?? 0.2;
    if (!Number.isFinite(this.jawRadiansPer1024))
      throw new SpeechFaceError('INVALID_FACE_OPTIONS', 'jawRadiansPer1024 must be a finite number');
    const idle = options.idle ?? true;
    if (typeof idle !== 'boolean') validateIdleOptions(idle);
    this.layers = new FapLayers(idle === false ? false : idle === true ? {} : idle);

    const meshes: Mesh[] = [];
    root.traverse((object) => {
      const mesh = object as Mesh;
      if (mesh.isMesh && mesh.morphTargetDictionary && mesh.morphTargetInfluences) meshes.push(mesh);
    });
    const allNames = meshes.flatMap((mesh) => Object.keys(mesh.morphTargetDictionary!));
    const overrides = options.morphTargetNames ?? {};
    const detected = detectConvention([...allNames, ...Object.keys(overrides)]);
    const chosen = convention === 'auto' ? detected.convention : convention;
    if (!chosen) {
      throw new SpeechFaceError(
        'NO_MORPH_TARGETS',
        `found ${allNames.length} morph targets (${allNames.slice(0, 8).join(', ') || 'none'}) and none named as ARKit, VRM or Oculus visemes`,
      );
    }
    this.convention = chosen;
    const byNormalized = new Map<string, MorphBinding[]>();
    for (const mesh of meshes) {
      for (const [name, index] of Object.entries(mesh.morphTargetDictionary!)) {
        const key = normalizeMorphName(name);
        byNormalized.set(key, [...(byNormalized.get(key) ?? []), { mesh, index }]);
      }
    }
    for (const [standard, spellings] of conventionNames(chosen)) {
      const override = overrides[standard];
      const candidates = override ? [override] : spellings;
      const found = candidates.flatMap((spelling) => byNormalized.get(normalizeMorphName(spelling)) ?? []);
      if (found.length > 0) this.morphs.set(standard, found);
    }

    root.updateMatrixWorld(true);
    const rootInverse = new Matrix4().copy(root.matrixWorld).invert();
    for (const name of ['head', 'jaw', 'leftEye', 'rightEye'] as const) {
      const bone = this.findBone(name, options.bones?.[name]);
      if (!bone) continue;
      const parentRest = new Quaternion();
      if (bone.parent) {
        new Matrix4()
          .multiplyMatrices(rootInverse, bone.parent.matrixWorld)
          .decompose(new Vector3(), parentRest, new Vector3());
      }
      this.bones[name] = { bone, rest: bone.quaternion.clone(), parentRest };
    }
  }

  /** The speech layer: a FAP frame (Float32Array of 69, FAP units), copied. */
  applyFaps(values: FapValues): void {
    this.assertReady();
    checkFapValues(values);
    this.layers.setSpeech(values);
  }

  setViseme(viseme: number | VisemeName | null, intensity = 1): void {
    this.assertReady();
    if (viseme === null) return this.layers.setViseme(null);
    let id: number;
    try {
      id = visemeId(viseme);
    } catch (error) {
      throw new SpeechFaceError('UNKNOWN_VISEME_OR_EXPRESSION', (error as Error).message);
    }
    this.layers.setViseme({ first: id, second: 0, blend: Math.min(1, Math.max(0, intensity)) * 63 });
  }

  setExpression(expression: ExpressionName | number, intensity = 1, fadeSeconds = 0.3): void {
    this.assertReady();
    const name = typeof expression === 'number' ? EXPRESSIONS[expression] : expression;
    if (!name) throw new SpeechFaceError('UNKNOWN_VISEME_OR_EXPRESSION', `expression ${expression} does not exist`);
    this.layers.setExpression(
      { first: name, firstIntensity: intensity, second: 'neutral', secondIntensity: 0 },
      fadeSeconds,
    );
  }

  /** Advances idle life and fades by `deltaTime` seconds, solves the weights and poses the avatar. */
  update(deltaTime: number): void {
    this.assertReady();
    this.faps.set(this.layers.compose(deltaTime));
    for (let inner = 4; inner <= 13; inner++)
      if (this.faps[inner + 47] === 0) this.faps[inner + 47] = this.faps[inner]!;
    constrainFaps(this.faps, { innerGap: 0, upperCompression: 240, lowerCompression: 300 });
    const eyeBones = Boolean(this.bones.leftEye || this.bones.rightEye);
    switch (this.convention) {
      case 'arkit': {
        const weights = this.arkit.solve(this.faps);
        for (const [name, weight] of Object.entries(weights)) {
          this.setWeight(name, eyeBones && name.startsWith('eyeLook') ? 0 : weight);
        }
        break;
      }
      case 'oculus': {
        const weights = this.oculus.solve(this.layers.speechPart);
        this.setWeight('sil', this.oculus.silence);
        OCULUS_VISEMES.slice(1).forEach((name, i) => this.setWeight(name, weights[i]!));
        break;
      }
      case 'vrm1':
      case 'vrm0':
        this.applyVrm(eyeBones);
        break;
    }
    this.poseBones();
  }

  /** Resets the avatar to its rest pose and releases it. */
  dispose(): void {
    if (this.state === 'disposed') return;
    for (const name of this.morphs.keys()) this.setWeight(name, 0);
    for (const binding of Object.values(this.bones)) binding.bone.quaternion.copy(binding.rest);
    this.state = 'disposed';
  }

  private applyVrm(eyeBones: boolean): void {
    const f = this.faps;
    const clamp = (value: number): number => Math.min(1, Math.max(0, value));
    const vowels = this.vowels.solve(this.layers.speechPart);
    (['aa', 'ee', 'ih', 'oh', 'ou'] as const).forEach((name, i) => this.setWeight(name, vowels[i]!));
    // Lid closure (FAP 19 + 21 = 1024 is shut) on the avatar's own left and right.
    const left = clamp((f[19]! + f[21]!) / 1024);
    const right = clamp((f[20]! + f[22]!) / 1024);
    if (this.morphs.has('blinkLeft') && this.morphs.has('blinkRight')) {
      this.setWeight('blinkLeft', left);
      this.setWeight('blinkRight', right);
    } else this.setWeight('blink', Math.min(left, right));
    const expression = (name: ExpressionName): number => this.layers.expressionWeight(name);
    this.setWeight('happy', expression('joy'));
    this.setWeight('angry', clamp(expression('anger') + 0.5 * expression('disgust')));
    this.setWeight('sad', clamp(expression('sadness') + 0.3 * expression('fear')));
    this.setWeight('surprised', clamp(expression('surprise') + 0.6 * expression('fear')));
    const yaw = (f[23]! + f[24]!) / 2;
    const pitch = (f[25]! + f[26]!) / 2;
    const look = eyeBones ? 0 : 1;
    this.setWeight('lookLeft', look * clamp(yaw / 30000));
    this.setWeight('lookRight', look * clamp(-yaw / 30000));
    this.setWeight('lookDown', look * clamp(pitch / 30000));
    this.setWeight('lookUp', look * clamp(-pitch / 30000));
  }

  private setWeight(name: string, weight: number): void {
    const safe = Number.isFinite(weight) ? Math.min(1, Math.max(0, weight)) : 0;
    this.weights[name] = safe;
    for (const { mesh, index } of this.morphs.get(name) ?? []) mesh.morphTargetInfluences![index] = safe;
  }

  private poseBones(): void {
    const f = this.faps;
    const s = this.facingSign;
    // In the avatar's space: pitch + = down (about +x when facing +z), yaw + = to its left, roll + = to its right.
    this.rotateBone('head', f[48]! * ANGLE_UNIT_RAD * s, f[49]! * ANGLE_UNIT_RAD, f[50]! * ANGLE_UNIT_RAD * s);
    if (!this.morphs.has('jawOpen') && !this.morphs.has('aa')) {
      this.rotateBone('jaw', ((f[3]! * this.jawRadiansPer1024) / 1024) * s, 0, 0);
    }
    this.rotateBone('leftEye', f[25]! * ANGLE_UNIT_RAD * s, f[23]! * ANGLE_UNIT_RAD, 0);
    this.rotateBone('rightEye', f[26]! * ANGLE_UNIT_RAD * s, f[24]! * ANGLE_UNIT_RAD, 0);
  }

  /** Sets a bone to its rest rotation followed by a rotation given in the binding root's axes. */
  private rotateBone(name: BoneName, pitch: number, yaw: number, roll: number): void {
    const binding = this.bones[name];
    if (!binding) return;
    const delta = new Quaternion().setFromEuler(new Euler(pitch, yaw, roll, 'YXZ'));
    // L' = P⁻¹ · D · P · L: the rotation D about the bone's origin, expressed in its parent's frame.
    const local = binding.parentRest
      .clone()
      .invert()
      .multiply(delta)
      .multiply(binding.parentRest)
      .multiply(binding.rest);
    binding.bone.quaternion.copy(local);
  }

  private findBone(name: BoneName, option: string | Object3D | null | undefined): Object3D | null {
    if (option === null) return null;
    if (option && typeof option !== 'string') return option;
    let found: Object3D | null = null;
    this.root.traverse((object) => {
      if (found || (object as Mesh).isMesh) return;
      if (option ? object.name === option : BONE_PATTERNS[name].test(object.name)) found = object;
    });
    if (option && !found)
      throw new SpeechFaceError('INVALID_FACE_OPTIONS', `bones.${name}: no object named '${option}' in the avatar`);
    return found;
  }

  private assertReady(): void {
    if (this.state === 'disposed') throw new SpeechFaceError('FACE_DISPOSED', 'this AvatarBinding was disposed');
  }
}
