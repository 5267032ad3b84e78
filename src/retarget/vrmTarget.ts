// A VRM loaded by @pixiv/three-vrm as a FaceTarget: the frame goes to its expression manager (VRM 1.0 preset
// names; three-vrm maps VRM 0.x's a/i/u/e/o, joy, sorrow, fun, blink_l … to them when it loads) and its look-at
// (yaw / pitch in degrees), which `vrm.update()` then applies, bone or expression look-at alike. Nothing here
// writes a morph weight or a bone: `vrm.update()` would reset the first, and the humanoid bones are the VRM's.
// three-vrm is not imported: the VRM is taken duck-typed, so it stays an optional peer.

import type { Object3D } from 'three';
import { SpeechFaceError } from '../errors.ts';
import type { ComposedFaps, FaceTarget } from '../fap/faceDriver.ts';
import type { LipClearance } from '../fap/fapLimits.ts';
import { VRM1_PRESETS, type AvatarConvention, type Vrm1Preset } from './nameConventions.ts';
import { VrmPresetSolver, vrmGazeDegrees } from './vrmPresets.ts';

/** The part of three-vrm's `VRMExpressionManager` the binding uses. */
export interface VrmExpressionManagerLike {
  setValue(name: string, weight: number): void;
  getExpression(name: string): unknown;
}

/** The part of three-vrm's `VRM` the binding uses (`gltf.userData.vrm` after `VRMLoaderPlugin`). */
export interface VrmLike {
  readonly scene: Object3D;
  readonly meta?: { readonly metaVersion?: string } | null;
  readonly expressionManager?: VrmExpressionManagerLike | null;
  /** `VRMLookAt`: `yaw` + = to the avatar's left, `pitch` + = down, degrees. */
  readonly lookAt?: { yaw: number; pitch: number } | null;
}

export interface VrmTargetOptions {
  /** Drive `vrm.lookAt` (yaw, pitch) with the eyes' FAPs (default true); false leaves the gaze to you. */
  lookAt?: boolean;
  /** The avatar's neutral lips for the no-crossing limit, MNS FAP units (default `DEFAULT_LIP_CLEARANCE`). */
  lipClearance?: LipClearance;
}

/** The presets the binding sets: the vowels, the blinks and the emotions (the look presets are the look-at's). */
const DRIVEN_PRESETS: readonly Vrm1Preset[] = VRM1_PRESETS.filter(
  (name) => name !== 'relaxed' && !name.startsWith('look'),
);

export class VrmTarget implements FaceTarget {
  readonly convention: AvatarConvention;
  readonly mouth = 'visemes' as const;
  readonly lipClearance: LipClearance | undefined;
  private readonly expressions: VrmExpressionManagerLike;
  private readonly present: ReadonlySet<string>;
  private readonly weightRecord: Record<string, number> = {};
  private readonly gaze = { yaw: 0, pitch: 0 };
  private readonly drivesLookAt: boolean;
  private readonly solver: VrmPresetSolver;
  private readonly sink = (preset: Vrm1Preset, weight: number): void => {
    const safe = Number.isFinite(weight) ? Math.min(1, Math.max(0, weight)) : 0;
    this.weightRecord[preset] = safe;
    if (this.present.has(preset)) this.expressions.setValue(preset, safe);
  };

  constructor(
    readonly vrm: VrmLike,
    options: VrmTargetOptions,
  ) {
    const manager = (vrm as Partial<VrmLike> | null)?.expressionManager;
    if (
      typeof (vrm as Partial<VrmLike> | null)?.scene !== 'object' ||
      typeof manager?.setValue !== 'function' ||
      typeof manager.getExpression !== 'function'
    ) {
      throw new SpeechFaceError(
        'INVALID_FACE_OPTIONS',
        `fromVrm(vrm) needs the VRM that @pixiv/three-vrm's VRMLoaderPlugin puts in gltf.userData.vrm (with a scene and an expressionManager), got ${describe(vrm)}: register the plugin (loader.register((parser) => new VRMLoaderPlugin(parser))) or use AvatarBinding.fromObject for a plain glTF`,
      );
    }
    if (options.lookAt !== undefined && typeof options.lookAt !== 'boolean') {
      throw new SpeechFaceError('INVALID_FACE_OPTIONS', `lookAt must be true or false, got ${String(options.lookAt)}`);
    }
    this.expressions = manager;
    this.present = new Set(DRIVEN_PRESETS.filter((name) => manager.getExpression(name) != null));
    if (this.present.size === 0) {
      throw new SpeechFaceError(
        'NO_MORPH_TARGETS',
        `the VRM's expression manager has none of the presets ${DRIVEN_PRESETS.join(', ')} (nor their VRM 0.x names a, i, u, e, o, blink, joy, angry, sorrow): add them to the model, or bind its morph targets with AvatarBinding.fromObject(vrm.scene, { morphTargetNames })`,
      );
    }
    this.convention = vrm.meta?.metaVersion === '0' ? 'vrm0' : 'vrm1';
    this.lipClearance = options.lipClearance;
    this.drivesLookAt = (options.lookAt ?? true) && vrm.lookAt != null;
    this.solver = new VrmPresetSolver(this.present.has('blinkLeft') && this.present.has('blinkRight'));
  }

  get root(): Object3D {
    return this.vrm.scene;
  }

  /** The last weights set, 0..1 by VRM 1.0 preset name. */
  get weights(): Readonly<Record<string, number>> {
    return this.weightRecord;
  }

  /** Sets the expression values and the look-at; `vrm.update()` shows them. */
  apply(frame: ComposedFaps): void {
    this.solver.solve(frame, this.sink);
    if (this.drivesLookAt) {
      vrmGazeDegrees(frame.values, this.gaze);
      this.vrm.lookAt!.yaw = this.gaze.yaw;
      this.vrm.lookAt!.pitch = this.gaze.pitch;
    }
  }

  /** Sets the expressions it drove back to 0 and the look-at back to straight ahead. */
  dispose(): void {
    for (const name of this.present) this.expressions.setValue(name, 0);
    if (this.drivesLookAt) {
      this.vrm.lookAt!.yaw = 0;
      this.vrm.lookAt!.pitch = 0;
    }
  }
}

function describe(value: unknown): string {
  if (value === null || typeof value !== 'object') return String(value);
  const keys = Object.keys(value).slice(0, 6);
  return `an object with ${keys.length > 0 ? keys.join(', ') : 'no own keys'}`;
}
