// Drives any glTF avatar with morph targets (ARKit-52, VRM 1.0 / 0.x presets, Oculus visemes, ARKit with Oculus
// visemes) and, where present, head, jaw and eye bones, from the same FAP frames as the default face: the shared
// FaceDriver with an AvatarTarget. A VRM loaded by @pixiv/three-vrm is driven through its expression manager and
// look-at instead (a VrmTarget).

import type { Object3D } from 'three';
import { FaceDriver, checkFaceDriverOptions, type FaceDriverOptions } from '../fap/faceDriver.ts';
import { AvatarTarget, type AvatarMouth, type AvatarTargetOptions } from './avatarTarget.ts';
import type { AvatarConvention } from './nameConventions.ts';
import { VrmTarget, type VrmLike, type VrmTargetOptions } from './vrmTarget.ts';

export interface AvatarBindingOptions extends FaceDriverOptions, AvatarTargetOptions {}

/** Options of `AvatarBinding.fromVrm`. */
export interface VrmBindingOptions extends FaceDriverOptions, VrmTargetOptions {}

/** What the binding reads back from either target. */
type BoundAvatar = (AvatarTarget | VrmTarget) & {
  readonly root: Object3D;
  readonly convention: AvatarConvention;
  readonly mouth: AvatarMouth;
  readonly weights: Readonly<Record<string, number>>;
};

export class AvatarBinding extends FaceDriver {
  private readonly avatar: BoundAvatar;

  /** Binds an avatar (a glTF scene or any Object3D with morph-target meshes). Bad options throw at once. */
  static fromObject(root: Object3D, options: AvatarBindingOptions = {}): AvatarBinding {
    checkFaceDriverOptions(options);
    return new AvatarBinding(new AvatarTarget(root, options), options);
  }

  /**
   * Binds a VRM loaded by @pixiv/three-vrm (`gltf.userData.vrm`, VRM 1.0 or 0.x): sets its expression manager's
   * presets and its look-at, which your `vrm.update(deltaTime)` after `binding.update(deltaTime)` shows. Its
   * humanoid bones are left to it (no head motion from FAPs 48-50). Bad options or a non-VRM throw at once.
   */
  static fromVrm(vrm: VrmLike, options: VrmBindingOptions = {}): AvatarBinding {
    checkFaceDriverOptions(options);
    return new AvatarBinding(new VrmTarget(vrm, options), options);
  }

  private constructor(avatar: BoundAvatar, options: FaceDriverOptions) {
    super(avatar, options);
    this.avatar = avatar;
  }

  /** The avatar's root, as bound (a VRM's `vrm.scene`). */
  get root(): Object3D {
    return this.avatar.root;
  }

  /** The naming convention detected (or given); a VRM's from its meta version. */
  get convention(): AvatarConvention {
    return this.avatar.convention;
  }

  /** What shows the speech: 'visemes' (Oculus visemes, VRM vowels) or 'arkit' (ARKit's jaw and mouth shapes). */
  get mouth(): AvatarMouth {
    return this.avatar.mouth;
  }

  /** The last weights set, 0..1 by standard name (a VRM's by VRM 1.0 preset name). */
  get weights(): Readonly<Record<string, number>> {
    return this.avatar.weights;
  }
}
