// The three.js stage: renderer, camera, lights, and the face being shown (the default MPEG-4 head, or an avatar
// driven through AvatarBinding). One face at a time; switching disposes the previous one.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { AvatarBinding, Mpeg4Face, createFaceLights, type FapValues } from '../src/index.ts';

export type FaceKind = 'mpeg4' | 'arkit' | 'vrm';

/** Shipped avatars, on this site. */
const AVATAR_URLS: Record<Exclude<FaceKind, 'mpeg4'>, string> = {
  arkit: '/avatars/arkit-face.glb',
  vrm: '/avatars/vrm-face.glb',
};

type Expression = Parameters<Mpeg4Face['setExpression']>[0];

interface ShownFace {
  kind: FaceKind;
  object: THREE.Object3D;
  applyFaps(values: FapValues): void;
  setExpression(expression: Expression, intensity: number): void;
  update(deltaTime: number): void;
  /** The composed FAPs applied at the last update (the default face), else the speech FAPs given. */
  composedFaps(): FapValues;
  dispose(): void;
}

export class Stage {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(24, 1, 0.01, 20);
  private face: ShownFace | null = null;
  private readonly lastSpeechFaps = new Float32Array(69);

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
    return this.face?.kind ?? null;
  }

  /** The default MPEG-4 face when it is the one shown (its feature points can be drawn), else null. */
  get mpeg4Face(): Mpeg4Face | null {
    return this.face?.object instanceof Mpeg4Face ? this.face.object : null;
  }

  /** Shows `kind`, disposing the face shown before. */
  async show(kind: FaceKind): Promise<void> {
    const next = kind === 'mpeg4' ? await this.createDefaultFace() : await this.createAvatar(kind);
    this.face?.dispose();
    if (this.face) this.scene.remove(this.face.object);
    this.face = next;
    this.scene.add(next.object);
  }

  applyFaps(values: FapValues): void {
    this.lastSpeechFaps.set(values);
    this.face?.applyFaps(values);
  }

  setExpression(expression: Expression, intensity: number): void {
    this.face?.setExpression(expression, intensity);
  }

  /** The FAPs the face shows now (see ShownFace.composedFaps). */
  composedFaps(): FapValues {
    return this.face?.composedFaps() ?? this.lastSpeechFaps;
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
    const face = await Mpeg4Face.create();
    face.frameCamera(this.camera);
    return {
      kind: 'mpeg4',
      object: face,
      applyFaps: (values) => face.applyFaps(values),
      setExpression: (expression, intensity) => face.setExpression(expression, intensity),
      update: (deltaTime) => face.update(deltaTime),
      composedFaps: () => face.faps,
      dispose: () => face.dispose(),
    };
  }

  private async createAvatar(kind: Exclude<FaceKind, 'mpeg4'>): Promise<ShownFace> {
    const gltf = await new GLTFLoader().loadAsync(AVATAR_URLS[kind]);
    const binding = AvatarBinding.fromObject(gltf.scene);
    frameObject(this.camera, gltf.scene);
    return {
      kind,
      object: gltf.scene,
      applyFaps: (values) => binding.applyFaps(values),
      setExpression: (expression, intensity) => binding.setExpression(expression, intensity),
      update: (deltaTime) => binding.update(deltaTime),
      composedFaps: () => this.lastSpeechFaps,
      dispose: () => binding.dispose(),
    };
  }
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
