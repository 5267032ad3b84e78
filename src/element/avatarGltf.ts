// How the element binds a loaded glTF avatar: a VRM that @pixiv/three-vrm's VRMLoaderPlugin has read
// (`gltf.userData.vrm`, given to the element through `gltfLoaderPlugins`) through its expression manager, anything else
// by its morph names. three-vrm is never imported here (an optional peer): the page passes the plugin, the VRM is taken
// duck-typed. Pure of the DOM, so Node tests drive it with GLTFLoader.parse.
import type { Object3D } from 'three';
import type { GLTFLoaderPlugin, GLTFParser } from 'three/addons/loaders/GLTFLoader.js';
import { SpeechFaceError, isSpeechFaceError } from '../errors.ts';
import { AvatarBinding } from '../retarget/AvatarBinding.ts';
import type { VrmLike } from '../retarget/vrmTarget.ts';

/** A glTF loader plugin as `GLTFLoader.register` takes it, e.g. `(parser) => new VRMLoaderPlugin(parser)`. */
export type GltfLoaderPluginFactory = (parser: GLTFParser) => GLTFLoaderPlugin;

/** The part of a loaded glTF the element reads (GLTFLoader's result). */
export interface LoadedGltf {
  readonly scene: Object3D;
  readonly userData?: Record<string, unknown>;
  readonly parser?: { readonly json?: { readonly extensionsUsed?: readonly string[] } };
}

/** A VRM (as three-vrm reads it) whose `update(deltaTime)` the element's frame loop calls after the binding's. */
export interface UpdatableVrm extends VrmLike {
  update(deltaTime: number): void;
}

export interface BoundAvatar {
  readonly root: Object3D;
  readonly binding: AvatarBinding;
  /** The VRM when three-vrm read the file, else undefined. */
  readonly vrm: UpdatableVrm | undefined;
  /** One frame (`deltaTime` in seconds): the binding first, then the VRM, as three-vrm requires. */
  update(deltaTime: number): void;
}

/** The glTF extensions that mark a VRM (1.0, 0.x). */
const VRM_EXTENSIONS = ['VRMC_vrm', 'VRM'];

/** Whether the file declares itself a VRM (its `extensionsUsed`), whether or not a plugin has read it. */
export function isVrmGltf(gltf: LoadedGltf): boolean {
  return gltf.parser?.json?.extensionsUsed?.some((name) => VRM_EXTENSIONS.includes(name)) ?? false;
}

/**
 * Binds `gltf` (from `url`): with `userData.vrm` → `AvatarBinding.fromVrm`, updated with `vrm.update` after the
 * binding; otherwise `AvatarBinding.fromObject(scene)`. A VRM file whose morph names match nothing throws
 * NO_MORPH_TARGETS naming the fix: pass three-vrm's VRMLoaderPlugin in `gltfLoaderPlugins`.
 */
export function bindGltfAvatar(gltf: LoadedGltf, url: string, idle: boolean): BoundAvatar {
  const vrm = gltf.userData?.['vrm'] as UpdatableVrm | undefined;
  if (vrm) {
    if (typeof vrm.update !== 'function')
      throw new SpeechFaceError(
        'INVALID_FACE_OPTIONS',
        `the avatar ${url}: gltf.userData.vrm has no update(deltaTime); pass @pixiv/three-vrm's VRMLoaderPlugin in gltfLoaderPlugins`,
      );
    const binding = AvatarBinding.fromVrm(vrm, { idle });
    return {
      root: vrm.scene,
      binding,
      vrm,
      update: (deltaTime) => {
        binding.update(deltaTime);
        vrm.update(deltaTime);
      },
    };
  }
  let binding: AvatarBinding;
  try {
    binding = AvatarBinding.fromObject(gltf.scene, { idle });
  } catch (error) {
    if (isVrmGltf(gltf) && isSpeechFaceError(error, 'NO_MORPH_TARGETS'))
      throw new SpeechFaceError(
        'NO_MORPH_TARGETS',
        `the avatar ${url} is a VRM whose morph targets carry the modeller's names (${error.problem}); its expressions are read by @pixiv/three-vrm: pass its loader plugin, el.configure({ gltfLoaderPlugins: [(parser) => new VRMLoaderPlugin(parser)] })`,
        { cause: error },
      );
    throw error;
  }
  return { root: gltf.scene, binding, vrm: undefined, update: (deltaTime) => binding.update(deltaTime) };
}
