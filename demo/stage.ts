// The three.js stage: renderer, camera, lights, and the face being shown (the default MPEG-4 head, or an avatar
// driven through AvatarBinding). One face at a time; switching disposes the previous one.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { AvatarBinding, Mpeg4Face, createFaceLights, type DrivenFaps, type FapValues } from '../src/index.ts';

export type FaceKind = 'mpeg4' | 'arkit' | 'vrm';

/** Shipped avatars, relative to the page (so the built site works from a sub-path). */
const AVATAR_URLS: Record<Exclude<FaceKind, 'mpeg4'>, string> = {
  arkit: './avatars/arkit-face.glb',
  vrm: './avatars/vrm-face.glb',
};

/** What is shown: both drive FAPs through the same core (FaceDriver), so the stage treats them alike. */
type ShownFace = Mpeg4Face | AvatarBinding;

export class Stage {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(24, 1, 0.01, 20);
  private face: ShownFace | null = null;
  private shownKind: FaceKind | null = null;

  constructor(private readonly canvas: HTMLCanvasElement) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, alpha: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, globalThis.devicePixelRatio || 1));
    this.scene.add(createFaceLights());
  }

  /** Whether this site can show `kind`: the default face always, an avatar when its GLB is served. */
  static async canShow(kind: FaceKind): Promise<boolean> {
    if (kind === 'mpeg4') return true;
    const response = await fetch(AVATAR_URLS[kind], { method: 'HEAD' }).catch(() => null);
    return response?.ok === true && !(response.headers.get('content-type') ?? '').startsWith('text/html');
  }

  get kind(): FaceKind | null {
    return this.shownKind;
  }

  /** The default MPEG-4 face when it is the one shown (its feature points can be drawn), else null. */
  get mpeg4Face(): Mpeg4Face | null {
    return this.face instanceof Mpeg4Face ? this.face : null;
  }

  /** Shows `kind`, disposing the face shown before. */
  async show(kind: FaceKind): Promise<void> {
    const next = kind === 'mpeg4' ? await this.createDefaultFace() : await this.createAvatar(kind);
    if (this.face) this.scene.remove(sceneObject(this.face));
    this.face?.dispose();
    this.face = next;
    this.shownKind = kind;
    this.scene.add(sceneObject(next));
  }

  /** The speech layer: a SpeechFace frame (its mask says which FAPs the speech drives). */
  applyFaps(faps: FapValues | DrivenFaps): void {
    this.face?.applyFaps(faps);
  }

  setExpression(...args: Parameters<Mpeg4Face['setExpression']>): void {
    this.face?.setExpression(...args);
  }

  /** The composed FAPs the face shows now (`[69]`, FAP units), or a neutral frame before the first face. */
  composedFaps(): Readonly<FapValues> {
    return this.face?.faps ?? NEUTRAL_FAPS;
  }

  /** Advances the face by `deltaTime` seconds and renders. */
  render(deltaTime: number): void {
    this.resize();
    this.face?.update(deltaTime);
    this.renderer.render(this.scene, this.camera);
  }

  /** Projects a world point to CSS pixels relative to the canvas. */
  project(world: THREE.Vector3): { x: number; y: number } {
    const point = world.clone().project(this.camera);
    return {
      x: ((point.x + 1) / 2) * this.canvas.clientWidth,
      y: ((1 - point.y) / 2) * this.canvas.clientHeight,
    };
  }

  dispose(): void {
    this.face?.dispose();
    this.renderer.dispose();
  }

  private resize(): void {
    const width = this.canvas.clientWidth;
    const height = this.canvas.clientHeight;
    const size = this.renderer.getSize(new THREE.Vector2());
    if (size.x === width && size.y === height) return;
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / Math.max(1, height);
    this.camera.updateProjectionMatrix();
  }

  private async createDefaultFace(): Promise<ShownFace> {
    const face = await Mpeg4Face.create({ idle: idleLifeWanted() });
    face.frameCamera(this.camera);
    return face;
  }

  private async createAvatar(kind: Exclude<FaceKind, 'mpeg4'>): Promise<ShownFace> {
    const gltf = await new GLTFLoader().loadAsync(AVATAR_URLS[kind]);
    frameObject(this.camera, gltf.scene);
    return AvatarBinding.fromObject(gltf.scene, { idle: idleLifeWanted() });
  }
}

/** Idle life (blinks, gaze, head drift) unless the visitor asked the system for reduced motion. */
function idleLifeWanted(): boolean {
  return !window.matchMedia('(prefers-reduced-motion: reduce)').matches;
}

const NEUTRAL_FAPS: Readonly<FapValues> = new Float32Array(69);

/** The Object3D a face puts in the scene: the default face is one; an avatar binding drives its glTF scene. */
function sceneObject(face: ShownFace): THREE.Object3D {
  return face instanceof Mpeg4Face ? face : face.root;
}

/** Points the camera at an object's bounding box, from the front (+z). */
function frameObject(camera: THREE.PerspectiveCamera, object: THREE.Object3D): void {
  const box = new THREE.Box3().setFromObject(object);
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3());
  const distance = (Math.max(size.x, size.y) / 2 / Math.tan(THREE.MathUtils.degToRad(camera.fov / 2))) * 1.3;
  camera.position.set(centre.x, centre.y, centre.z + distance + size.z / 2);
  camera.lookAt(centre);
}
