// The avatar side of AvatarBinding: finds a glTF avatar's morph targets (ARKit-52, VRM 1.0 / 0.x presets, Oculus
// visemes) and head, jaw and eye bones, and shows a composed FAP frame on them. Layering, coupling and limits are
// the FaceDriver's; nothing here allocates per frame.

import { Euler, Matrix4, Quaternion, Vector3, type Mesh, type Object3D } from 'three';
import { SpeechFaceError } from '../errors.ts';
import { checkOneOf, type ComposedFaps, type FaceTarget } from '../fap/faceDriver.ts';
import { FAP_ANGLE_UNIT_RAD } from '../fap/fapFrame.ts';
import type { LipClearance } from '../fap/fapLimits.ts';
import { ARKIT_BLENDSHAPES } from './arkitShapes.ts';
import { ARKIT_REGIONS, FapToArkit } from './fapToArkit.ts';
import { FapToVisemes } from './fapToVisemes.ts';
import { VrmPresetSolver } from './vrmPresets.ts';
import {
  AVATAR_CONVENTIONS,
  OCULUS_VISEMES,
  VRM1_PRESETS,
  conventionNames,
  detectConvention,
  normalizeMorphName,
  type AvatarConvention,
} from './nameConventions.ts';

export interface AvatarTargetOptions {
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
  /**
   * Which way the avatar faces in its own space: '+z' (glTF, VRM 1.0; default) or '-z' (VRM 0.x). Decides what
   * "left" means for the bones.
   */
  facing?: '+z' | '-z';
  /** Jaw rotation per unit of FAP 3, rad per 1024 (default 0.2: FAP3 = 1024 opens the jaw bone 11.5°). */
  jawRadiansPer1024?: number;
  /** The avatar's neutral lips for the no-crossing limit, MNS FAP units (default `DEFAULT_LIP_CLEARANCE`). */
  lipClearance?: LipClearance;
  /**
   * What shows the speech on an ARKit avatar that also has the Oculus visemes (Ready Player Me, Avaturn:
   * `viseme_PP` … `viseme_U` beside `jawOpen`, `mouthClose`, …). 'auto' (default): 'visemes' when all 14 (`sil`
   * optional) are there, else 'arkit'. 'visemes': the speech on the visemes only; the ARKit shapes show the rest
   * (lids, brows, cheeks, gaze, and an expression's share of the mouth such as a smile), their jaw and lip
   * articulation shapes held at 0, so nothing opens the mouth twice. 'arkit': everything on the ARKit shapes, the
   * visemes left untouched.
   */
  mouth?: 'auto' | AvatarMouth;
}

/** How an avatar shows the speech: its viseme-like shapes (Oculus visemes, VRM vowels) or ARKit's mouth shapes. */
export type AvatarMouth = 'arkit' | 'visemes';

interface MorphBinding {
  mesh: Mesh;
  index: number;
}

type BoneName = 'head' | 'jaw' | 'leftEye' | 'rightEye';
const BONE_NAMES: readonly BoneName[] = ['head', 'jaw', 'leftEye', 'rightEye'];

interface BoneBinding {
  bone: Object3D;
  rest: Quaternion;
  /** Rotation of the bone's parent at rest, relative to the binding's root. */
  parentRest: Quaternion;
  /** `parentRest` inverted, kept so posing needs no inversion per frame. */
  parentRestInverse: Quaternion;
}

const BONE_PATTERNS: Record<BoneName, RegExp> = {
  head: /^(?!.*(top|end|neck)).*head/i,
  jaw: /jaw/i,
  leftEye: /(left.*eye|eye.*(left|[._]l$))/i,
  rightEye: /(right.*eye|eye.*(right|[._]r$))/i,
};

const FACINGS = ['+z', '-z'] as const;
const MOUTHS = ['auto', 'arkit', 'visemes'] as const;
/** The ARKit mouth shapes an expression shapes: corners (smile, frown, dimple, stretch) and sideways. */
const EXPRESSIVE_MOUTH = /^mouth(Smile|Frown|Dimple|Stretch|Left$|Right$)/;
/** The ARKit shapes that articulate speech (jaw, lip closure and rounding, tongue): held at 0 when visemes speak. */
const ARTICULATION_SHAPES: ReadonlySet<string> = new Set([
  ...ARKIT_REGIONS.mouth!.shapes.filter((shape) => !EXPRESSIVE_MOUTH.test(shape)),
  'tongueOut',
]);
/** Eye rotation (1e-5 rad) at which a VRM look preset is full. */
const FULL_LOOK = 30_000;

// Scratch objects for posing bones, as three.js keeps them at module scope: no allocation per frame.
const scratchEuler = new Euler();
const scratchDelta = new Quaternion();

function clamp01(value: number): number {
  return Math.min(1, Math.max(0, value));
}

export class AvatarTarget implements FaceTarget {
  readonly convention: AvatarConvention;
  /** What shows the speech: the visemes (Oculus, VRM vowels) or the ARKit mouth shapes. */
  readonly mouth: AvatarMouth;
  /** `[69]` the frame with the speech taken out of the mouth FAPs, for the ARKit shapes beside visemes. */
  private readonly nonSpeech = new Float32Array(69);
  /** The last weight set per standard name (0..1), in `weightNames`' order: a typed array, so no boxing per frame. */
  private readonly weightValues: Float64Array;
  private readonly weightIndex = new Map<string, number>();
  private readonly weightRecord: Record<string, number> = {};
  /** 1 for the names a weight was ever set for (the record lists only those). */
  private readonly touched: Uint8Array;
  readonly lipClearance: LipClearance | undefined;
  private readonly morphs = new Map<string, MorphBinding[]>();
  private readonly bones: Partial<Record<BoneName, BoneBinding>> = {};
  private readonly arkit = new FapToArkit();
  private readonly oculus = new FapToVisemes(OCULUS_VISEMES.map((_, i) => i).slice(1));
  private readonly vrmPresets: VrmPresetSolver | null;
  private readonly setPreset = (name: string, weight: number): void => this.setWeight(name, weight);
  private readonly facingSign: 1 | -1;
  private readonly jawRadiansPer1024: number;
  /** Whether eye bones carry the gaze (then the look shapes stay at 0). */
  private readonly eyeBones: boolean;
  /** Whether a jaw shape opens the mouth (then the jaw bone stays at rest). */
  private readonly jawShape: boolean;

  constructor(
    readonly root: Object3D,
    options: AvatarTargetOptions,
  ) {
    const convention = checkOneOf('convention', options.convention ?? 'auto', ['auto', ...AVATAR_CONVENTIONS]);
    const mouth = checkOneOf('mouth', options.mouth ?? 'auto', MOUTHS);
    this.facingSign = checkOneOf('facing', options.facing ?? '+z', FACINGS) === '+z' ? 1 : -1;
    this.jawRadiansPer1024 = options.jawRadiansPer1024 ?? 0.2;
    if (!Number.isFinite(this.jawRadiansPer1024)) {
      throw new SpeechFaceError(
        'INVALID_FACE_OPTIONS',
        `jawRadiansPer1024 must be a finite number, got ${this.jawRadiansPer1024}`,
      );
    }
    this.lipClearance = options.lipClearance;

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
    this.mouth = chosen === 'arkit' ? 'arkit' : 'visemes';
    if (chosen === 'arkit' && mouth !== 'arkit') {
      // Ready Player Me / Avaturn: ARKit-52 and the Oculus visemes on one head.
      const visemes = new Map<string, MorphBinding[]>();
      for (const [standard, spellings] of conventionNames('oculus')) {
        const override = overrides[standard];
        const found = (override ? [override] : spellings).flatMap(
          (spelling) => byNormalized.get(normalizeMorphName(spelling)) ?? [],
        );
        if (found.length > 0) visemes.set(standard, found);
      }
      const complete = OCULUS_VISEMES.every((name) => name === 'sil' || visemes.has(name));
      if (mouth === 'visemes' && !complete) {
        const missing = OCULUS_VISEMES.filter((name) => name !== 'sil' && !visemes.has(name));
        throw new SpeechFaceError(
          'INVALID_FACE_OPTIONS',
          `mouth: 'visemes' needs the Oculus visemes on the avatar, and viseme_${missing.join(', viseme_')} are missing: give their names in morphTargetNames or use mouth: 'arkit'`,
        );
      }
      if (complete) {
        this.mouth = 'visemes';
        for (const [name, bindings] of visemes) this.morphs.set(name, bindings);
      }
    } else if (chosen !== 'arkit' && mouth === 'arkit') {
      throw new SpeechFaceError(
        'INVALID_FACE_OPTIONS',
        `mouth: 'arkit' needs ARKit mouth shapes, and the avatar's morph targets are named as ${chosen}: leave mouth at 'auto'`,
      );
    }

    root.updateMatrixWorld(true);
    const rootInverse = new Matrix4().copy(root.matrixWorld).invert();
    for (const name of BONE_NAMES) {
      const bone = this.findBone(name, options.bones?.[name]);
      if (!bone) continue;
      const parentRest = new Quaternion();
      if (bone.parent) {
        new Matrix4()
          .multiplyMatrices(rootInverse, bone.parent.matrixWorld)
          .decompose(new Vector3(), parentRest, new Vector3());
      }
      this.bones[name] = {
        bone,
        rest: bone.quaternion.clone(),
        parentRest,
        parentRestInverse: parentRest.clone().invert(),
      };
    }
    // Every name setWeight is called with, whichever convention: ARKit shapes, Oculus visemes, VRM presets.
    const names = new Set<string>([
      ...ARKIT_BLENDSHAPES,
      ...OCULUS_VISEMES,
      ...VRM1_PRESETS,
      ...conventionNames(chosen).keys(),
    ]);
    for (const name of names) this.weightIndex.set(name, this.weightIndex.size);
    this.weightValues = new Float64Array(this.weightIndex.size);
    this.touched = new Uint8Array(this.weightIndex.size);
    this.eyeBones = Boolean(this.bones.leftEye || this.bones.rightEye);
    this.jawShape = this.morphs.has('jawOpen') || this.morphs.has('aa');
    this.vrmPresets =
      chosen === 'vrm1' || chosen === 'vrm0'
        ? new VrmPresetSolver(this.morphs.has('blinkLeft') && this.morphs.has('blinkRight'))
        : null;
  }

  /** The last weights set, 0..1 by standard name (a record filled when read). */
  get weights(): Readonly<Record<string, number>> {
    for (const [name, index] of this.weightIndex) {
      if (this.touched[index]) this.weightRecord[name] = this.weightValues[index]!;
    }
    return this.weightRecord;
  }

  /** Solves the morph weights for the frame and poses the bones. */
  apply(frame: ComposedFaps): void {
    switch (this.convention) {
      case 'arkit': {
        const visemes = this.mouth === 'visemes';
        const weights = this.arkit.solveShapes(visemes ? this.withoutSpeech(frame) : frame.values);
        for (let i = 0; i < ARKIT_BLENDSHAPES.length; i++) {
          const name = ARKIT_BLENDSHAPES[i]!;
          const held = (this.eyeBones && name.startsWith('eyeLook')) || (visemes && ARTICULATION_SHAPES.has(name));
          this.setWeight(name, held ? 0 : weights[i]!);
        }
        if (visemes) this.applyOculus(frame);
        break;
      }
      case 'oculus':
        this.applyOculus(frame);
        break;
      case 'vrm1':
      case 'vrm0':
        this.applyVrm(frame);
        break;
    }
    this.poseBones(frame.values);
  }

  /** Resets the avatar to its rest pose. */
  dispose(): void {
    for (const name of this.morphs.keys()) this.setWeight(name, 0);
    for (const binding of Object.values(this.bones)) binding.bone.quaternion.copy(binding.rest);
  }

  private applyOculus(frame: ComposedFaps): void {
    const weights = this.oculus.solve(frame.speech);
    this.setWeight('sil', this.oculus.silence);
    for (let i = 1; i < OCULUS_VISEMES.length; i++) this.setWeight(OCULUS_VISEMES[i]!, weights[i - 1]!);
  }

  /** The frame with the speech layer taken out of the mouth FAPs: what an expression adds there. */
  private withoutSpeech(frame: ComposedFaps): Float32Array {
    this.nonSpeech.set(frame.values);
    for (const fap of ARKIT_REGIONS.mouth!.faps) this.nonSpeech[fap] = frame.values[fap]! - frame.speech[fap]!;
    return this.nonSpeech;
  }

  private applyVrm(frame: ComposedFaps): void {
    const f = frame.values;
    this.vrmPresets!.solve(frame, this.setPreset);
    const yaw = (f[23]! + f[24]!) / 2;
    const pitch = (f[25]! + f[26]!) / 2;
    const look = this.eyeBones ? 0 : 1;
    this.setWeight('lookLeft', look * clamp01(yaw / FULL_LOOK));
    this.setWeight('lookRight', look * clamp01(-yaw / FULL_LOOK));
    this.setWeight('lookDown', look * clamp01(pitch / FULL_LOOK));
    this.setWeight('lookUp', look * clamp01(-pitch / FULL_LOOK));
  }

  private setWeight(name: string, weight: number): void {
    const safe = Number.isFinite(weight) ? clamp01(weight) : 0;
    const index = this.weightIndex.get(name)!;
    this.weightValues[index] = safe;
    this.touched[index] = 1;
    const bindings = this.morphs.get(name);
    if (!bindings) return;
    for (const { mesh, index } of bindings) mesh.morphTargetInfluences![index] = safe;
  }

  private poseBones(f: ComposedFaps['values']): void {
    const s = this.facingSign;
    const angle = FAP_ANGLE_UNIT_RAD;
    // In the avatar's space: pitch + = down (about +x when facing +z), yaw + = to its left, roll + = to its right.
    this.rotateBone('head', f[48]! * angle * s, f[49]! * angle, f[50]! * angle * s);
    if (!this.jawShape) this.rotateBone('jaw', ((f[3]! * this.jawRadiansPer1024) / 1024) * s, 0, 0);
    this.rotateBone('leftEye', f[25]! * angle * s, f[23]! * angle, 0);
    this.rotateBone('rightEye', f[26]! * angle * s, f[24]! * angle, 0);
  }

  /** Sets a bone to its rest rotation followed by a rotation given in the binding root's axes. */
  private rotateBone(name: BoneName, pitch: number, yaw: number, roll: number): void {
    const binding = this.bones[name];
    if (!binding) return;
    scratchDelta.setFromEuler(scratchEuler.set(pitch, yaw, roll, 'YXZ'));
    // L' = P⁻¹ · D · P · L: the rotation D about the bone's origin, expressed in its parent's frame.
    binding.bone.quaternion
      .copy(binding.parentRestInverse)
      .multiply(scratchDelta)
      .multiply(binding.parentRest)
      .multiply(binding.rest);
  }

  private findBone(name: BoneName, option: string | Object3D | null | undefined): Object3D | null {
    if (option === null) return null;
    if (option && typeof option !== 'string') return option;
    let found: Object3D | null = null;
    this.root.traverse((object) => {
      if (found || (object as Mesh).isMesh) return;
      if (option ? object.name === option : BONE_PATTERNS[name].test(object.name)) found = object;
    });
    if (option && !found) {
      throw new SpeechFaceError('INVALID_FACE_OPTIONS', `bones.${name}: no object named '${option}' in the avatar`);
    }
    return found;
  }
}
