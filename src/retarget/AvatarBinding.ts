// Drives any glTF avatar with morph targets (ARKit-52, VRM 1.0 / 0.x presets, Oculus visemes) and, where
// present, head, jaw and eye bones, from the same FAP frames as the default face: the shared FaceDriver with an
// AvatarTarget.

import type { Object3D } from 'three';
import { FaceDriver, checkFaceDriverOptions, type FaceDriverOptions } from '../fap/faceDriver.ts';
import { AvatarTarget, type AvatarTargetOptions } from './avatarTarget.ts';
import type { AvatarConvention } from './nameConventions.ts';

export interface AvatarBindingOptions extends FaceDriverOptions, AvatarTargetOptions {}

export class AvatarBinding extends FaceDriver {
  private readonly avatar: AvatarTarget;

  /** Binds an avatar (a glTF scene or any Object3D with morph-target meshes). Bad options throw at once. */
  static fromObject(root: Object3D, options: AvatarBindingOptions = {}): AvatarBinding {
    checkFaceDriverOptions(options);
    return new AvatarBinding(new AvatarTarget(root, options), options);
  }

  private constructor(avatar: AvatarTarget, options: AvatarBindingOptions) {
    super(avatar, options);
    this.avatar = avatar;
  }

  /** The avatar's root, as bound. */
  get root(): Object3D {
    return this.avatar.root;
  }

  /** The naming convention detected (or given). */
  get convention(): AvatarConvention {
    return this.avatar.convention;
  }

  /** The last morph weights set, 0..1 by standard name. */
  get weights(): Readonly<Record<string, number>> {
    return this.avatar.weights;
  }
}
