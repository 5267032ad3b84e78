// The face an element shows: the default MPEG-4 head, or a glTF avatar (ARKit-52, VRM, Oculus visemes) bound by
// AvatarBinding. Both are driven by one FaceDriver, so the element treats them alike.
import {
  Box3,
  LoaderUtils,
  MathUtils,
  Vector3,
  type Material,
  type Mesh,
  type Object3D,
  type PerspectiveCamera,
} from 'three';
import { SpeechFaceError } from '../errors.ts';
import type { FaceDriver } from '../fap/faceDriver.ts';
import { Mpeg4Face } from '../face/Mpeg4Face.ts';
import { bindGltfAvatar, type GltfLoaderPluginFactory } from './avatarGltf.ts';

export interface ElementFace {
  /** What goes into the scene. */
  readonly object: Object3D;
  /** The core that takes speech frames and expressions (`applyFaps`, `setExpression`, `update`, `faps`). */
  readonly driver: FaceDriver;
  /** One drawn frame, `deltaTime` in seconds: the driver's update (then a VRM's own `vrm.update`). */
  update(deltaTime: number): void;
  /** Points `camera` (its aspect already set) at the face so that the whole head fits. */
  frame(camera: PerspectiveCamera): void;
  /** Frees geometries, materials and textures and takes the object out of the scene. */
  dispose(): void;
}

/** Camera distance of the default face at aspect 1, metres (Mpeg4Face.frameCamera's own default). */
const DEFAULT_FACE_DISTANCE_METRES = 0.8;
/** Room around an avatar's bounding box. */
const AVATAR_MARGIN = 1.25;

/** A glTF avatar: its URL (named in errors; its folder resolves the file's relative URIs) and its downloaded bytes. */
export interface AvatarFile {
  readonly url: string;
  readonly bytes: ArrayBuffer;
}

/**
 * Builds the face: `avatar` undefined → the default head; else that glTF, parsed with `plugins` registered (e.g.
 * three-vrm's VRMLoaderPlugin).
 */
export async function loadElementFace(
  avatar: AvatarFile | undefined,
  idle: boolean,
  plugins: readonly GltfLoaderPluginFactory[] = [],
): Promise<ElementFace> {
  return avatar === undefined ? defaultFace(idle) : avatarFace(avatar, idle, plugins);
}

async function defaultFace(idle: boolean): Promise<ElementFace> {
  const face = await Mpeg4Face.create({ idle });
  return {
    object: face,
    driver: face.driver,
    update: (deltaTime) => face.driver.update(deltaTime),
    // A narrow canvas (aspect < 1) moves back so that the head's width still fits.
    frame: (camera) => face.frameCamera(camera, DEFAULT_FACE_DISTANCE_METRES / Math.min(1, camera.aspect)),
    dispose: () => face.dispose(),
  };
}

async function avatarFace(
  { url, bytes }: AvatarFile,
  idle: boolean,
  plugins: readonly GltfLoaderPluginFactory[],
): Promise<ElementFace> {
  // Loaded only for avatars: a page showing the default head needs no three/addons.
  const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
  const loader = new GLTFLoader();
  for (const plugin of plugins) loader.register(plugin);
  let gltf: Awaited<ReturnType<typeof loader.parseAsync>>;
  try {
    gltf = await loader.parseAsync(bytes, LoaderUtils.extractUrlBase(url));
  } catch (error) {
    throw new SpeechFaceError(
      'AVATAR_LOAD_FAILED',
      `the avatar ${url} could not be loaded as glTF (${String(error)})`,
      {
        cause: error,
      },
    );
  }
  const { root, binding, update } = bindGltfAvatar(gltf, url, idle);
  const facing = binding.convention === 'vrm0' ? -1 : 1; // VRM 0.x models face -z
  return {
    object: root,
    driver: binding,
    update,
    frame: (camera) => frameBox(camera, faceBox(root), facing),
    dispose: () => {
      binding.dispose();
      root.removeFromParent();
      disposeObject(root);
    },
  };
}

/** The box of the meshes with morph targets (the face), or of the whole avatar when none has any. */
function faceBox(root: Object3D): Box3 {
  const box = new Box3();
  root.updateWorldMatrix(true, true);
  root.traverse((object) => {
    const mesh = object as Mesh;
    if (mesh.isMesh && mesh.morphTargetInfluences?.length) box.expandByObject(mesh);
  });
  return box.isEmpty() ? box.setFromObject(root) : box;
}

/** From the front (`facing` +1: +z, −1: −z), far enough that the box fits both the width and the height. */
function frameBox(camera: PerspectiveCamera, box: Box3, facing: number): void {
  const centre = box.getCenter(new Vector3());
  const size = box.getSize(new Vector3());
  const halfHeightRad = MathUtils.degToRad(camera.fov / 2);
  const fitHeight = size.y / 2 / Math.tan(halfHeightRad);
  const fitWidth = size.x / 2 / (Math.tan(halfHeightRad) * camera.aspect);
  const distance = Math.max(fitHeight, fitWidth) * AVATAR_MARGIN + size.z / 2;
  camera.position.set(centre.x, centre.y, centre.z + facing * distance);
  camera.lookAt(centre);
  camera.near = distance / 100;
  camera.far = distance * 10;
  camera.updateProjectionMatrix();
}

/** Frees what a loaded glTF holds: geometries, materials and their textures. */
function disposeObject(root: Object3D): void {
  root.traverse((object) => {
    const mesh = object as Mesh;
    if (!mesh.isMesh) return;
    mesh.geometry.dispose();
    const materials: Material[] = Array.isArray(mesh.material) ? mesh.material : [mesh.material];
    for (const material of materials) {
      for (const value of Object.values(material))
        if (value && typeof value === 'object' && 'isTexture' in value) (value as { dispose(): void }).dispose();
      material.dispose();
    }
  });
}
