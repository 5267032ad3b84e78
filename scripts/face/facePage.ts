// A page that shows the default face for the README images and the screenshot tests: window.facePage lets the
// driver set FAPs, visemes and expressions and render one frame (no animation loop of its own).

import { ACESFilmicToneMapping, Color, PerspectiveCamera, SRGBColorSpace, Scene, Vector3, WebGLRenderer } from 'three';
import { Mpeg4Face, createFaceLights, createFapMask, createFapValues, type ExpressionName } from '../../src/index.ts';

export interface FaceState {
  faps?: Record<number, number>;
  viseme?: number | null;
  expression?: ExpressionName;
  intensity?: number;
  /** Camera orbit about the vertical axis, rad. */
  yaw?: number;
}

export interface FacePage {
  /** Sets the speech FAPs (FAP number → value), a viseme and an expression, then renders one frame. */
  show(state: {
    faps?: Record<number, number>;
    viseme?: number | null;
    expression?: ExpressionName;
    intensity?: number;
    yaw?: number;
  }): void;
  /** Renders `state` and keeps its pixels under `name` (for `difference`). */
  snapshot(name: string, state: FaceState): void;
  /** Mean absolute RGB difference (0-255) of two snapshots inside a box of ±`radius` px around `centre`. */
  difference(a: string, b: string, centre: [number, number], radius: number): number;
  /** Where a face landmark (0-477, neutral position) falls on the canvas, px from the top left. */
  screenPoint(landmark: number): [number, number];
  /** Share of pixels that differ from the background colour. */
  coverage(name: string): number;
  /** Milliseconds the face took to build. */
  buildMilliseconds: number;
  face: Mpeg4Face;
}

declare global {
  interface Window {
    facePage?: FacePage;
    facePageError?: string;
  }
}

async function main(): Promise<void> {
  const canvas = document.querySelector<HTMLCanvasElement>('#view')!;
  const renderer = new WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.outputColorSpace = SRGBColorSpace;
  renderer.toneMapping = ACESFilmicToneMapping;
  const scene = new Scene();
  scene.background = new Color('#1d2026');
  scene.add(createFaceLights());
  const started = performance.now();
  const fields = new URLSearchParams(location.search).get('fields') === 'data' ? 'data' : 'hand';
  const face = await Mpeg4Face.create({ idle: false, fields });
  const buildMilliseconds = performance.now() - started;
  scene.add(face);
  const camera = new PerspectiveCamera(24, canvas.width / canvas.height, 0.05, 10);
  face.frameCamera(camera);
  const show = ({ faps = {}, viseme = null, expression = 'neutral', intensity = 1, yaw = 0 }: FaceState): void => {
    // Only the FAPs given are driven: a viseme shows through the others.
    const values = createFapValues();
    const driven = createFapMask();
    for (const [fap, value] of Object.entries(faps)) {
      values[Number(fap)] = value;
      driven[Number(fap)] = 1;
    }
    face.applyFaps({ values, driven });
    face.setViseme(viseme);
    face.setExpression(expression, expression === 'neutral' ? 0 : intensity, 0);
    face.update(0);
    face.frameCamera(camera);
    // Orbit the camera about the vertical axis through the face's origin for a three-quarter view.
    camera.position.applyAxisAngle(new Vector3(0, 1, 0), yaw);
    camera.lookAt(0, 0.025, 0.07);
    renderer.render(scene, camera);
  };
  const snapshots = new Map<string, Uint8ClampedArray>();
  const reader = document.createElement('canvas');
  reader.width = canvas.width;
  reader.height = canvas.height;
  const context = reader.getContext('2d', { willReadFrequently: true })!;
  const pixels = (name: string): Uint8ClampedArray => {
    const found = snapshots.get(name);
    if (!found) throw new Error(`no snapshot named ${name}`);
    return found;
  };
  window.facePage = {
    buildMilliseconds,
    face,
    show,
    snapshot: (name, state) => {
      show(state);
      context.drawImage(canvas, 0, 0);
      snapshots.set(name, context.getImageData(0, 0, reader.width, reader.height).data);
    },
    difference: (a, b, [cx, cy], radius) => {
      const first = pixels(a);
      const second = pixels(b);
      let sum = 0;
      let count = 0;
      for (let y = Math.max(0, Math.round(cy - radius)); y < Math.min(reader.height, cy + radius); y++) {
        for (let x = Math.max(0, Math.round(cx - radius)); x < Math.min(reader.width, cx + radius); x++) {
          const i = 4 * (y * reader.width + x);
          for (let c = 0; c < 3; c++) sum += Math.abs(first[i + c]! - second[i + c]!);
          count += 3;
        }
      }
      return sum / count;
    },
    screenPoint: (landmark) => {
      face.updateWorldMatrix(true, true);
      const [x, y, z] = [0, 1, 2].map((k) => face.rig.landmarks[3 * landmark + k]!) as [number, number, number];
      const point = face.rig.root.localToWorld(new Vector3(x, y, z)).project(camera);
      return [((point.x + 1) / 2) * canvas.width, ((1 - point.y) / 2) * canvas.height];
    },
    coverage: (name) => {
      const data = pixels(name);
      const background = [0x1d, 0x20, 0x26];
      let covered = 0;
      for (let i = 0; i < data.length; i += 4) {
        if (
          Math.abs(data[i]! - background[0]!) +
            Math.abs(data[i + 1]! - background[1]!) +
            Math.abs(data[i + 2]! - background[2]!) >
          30
        )
          covered++;
      }
      return covered / (data.length / 4);
    },
  };
}

main().catch((error: unknown) => {
  window.facePageError = String(error instanceof Error ? error.stack : error);
});
