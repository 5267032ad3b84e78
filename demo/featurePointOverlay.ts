// The MPEG-4 feature points of the default face, drawn over it: each FDP's mesh vertex after morph targets and
// skinning (three.js `SkinnedMesh.getVertexPosition`), projected with the stage's camera. Also gives the mouth's
// box on the page (for the test hook): the lip and chin points, with a margin for the open mouth.
import * as THREE from 'three';
import { FDP_LANDMARK, type Mpeg4Face } from '../src/index.ts';

/** FDP groups drawn, with a colour each: 2 chin/lips, 3 eyes, 4 brows, 5 cheeks, 8 outer lips, 9 nose. */
const GROUP_COLOURS: Record<string, string> = {
  '2': '#ff6b6b',
  '3': '#4dabf7',
  '4': '#b197fc',
  '5': '#ffd43b',
  '8': '#ff8787',
  '9': '#63e6be',
};
/** The face mask's vertices are the MediaPipe landmarks 0-467, in order (src/face/headGeometry.ts). */
const FACE_MASK_VERTICES = 468;
const MOUTH_MARGIN = 0.35;

export interface PagePoint {
  fdp: string;
  x: number;
  y: number;
}

export class FeaturePointOverlay {
  private readonly context: CanvasRenderingContext2D;
  private readonly vertex = new THREE.Vector3();
  visible = false;

  constructor(private readonly canvas: HTMLCanvasElement) {
    const context = canvas.getContext('2d');
    if (!context) throw new Error('the overlay needs a 2D canvas context');
    this.context = context;
  }

  /** The face's feature points in CSS pixels of the canvas, after the last update. */
  project(face: Mpeg4Face, camera: THREE.Camera): PagePoint[] {
    const mesh = face.rig.mesh;
    mesh.updateWorldMatrix(true, false);
    const points: PagePoint[] = [];
    for (const [fdp, landmark] of Object.entries(FDP_LANDMARK)) {
      const group = fdp.split('.')[0]!;
      if (landmark >= FACE_MASK_VERTICES || !GROUP_COLOURS[group]) continue;
      mesh.getVertexPosition(landmark, this.vertex);
      this.vertex.applyMatrix4(mesh.matrixWorld).project(camera);
      points.push({
        fdp,
        x: ((this.vertex.x + 1) / 2) * this.canvas.clientWidth,
        y: ((1 - this.vertex.y) / 2) * this.canvas.clientHeight,
      });
    }
    return points;
  }

  draw(points: readonly PagePoint[]): void {
    const { canvas, context } = this;
    const pixelRatio = globalThis.devicePixelRatio || 1;
    const width = Math.round(canvas.clientWidth * pixelRatio);
    const height = Math.round(canvas.clientHeight * pixelRatio);
    if (canvas.width !== width || canvas.height !== height) {
      canvas.width = width;
      canvas.height = height;
    }
    context.clearRect(0, 0, width, height);
    if (!this.visible) return;
    context.font = `${10 * pixelRatio}px system-ui, sans-serif`;
    for (const point of points) {
      context.fillStyle = GROUP_COLOURS[point.fdp.split('.')[0]!] ?? '#fff';
      context.beginPath();
      context.arc(point.x * pixelRatio, point.y * pixelRatio, 3 * pixelRatio, 0, 2 * Math.PI);
      context.fill();
      context.fillText(point.fdp, (point.x + 4) * pixelRatio, (point.y - 4) * pixelRatio);
    }
  }
}

/** The box around the lips and the chin (FDP groups 2 and 8), widened by a margin; CSS pixels. */
export function mouthBox(points: readonly PagePoint[]): { x: number; y: number; width: number; height: number } | null {
  const mouth = points.filter((point) => point.fdp.startsWith('2.') || point.fdp.startsWith('8.'));
  if (mouth.length === 0) return null;
  const xs = mouth.map((point) => point.x);
  const ys = mouth.map((point) => point.y);
  const [left, right, top, bottom] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const marginX = (right - left) * MOUTH_MARGIN;
  const marginY = (bottom - top) * MOUTH_MARGIN;
  return {
    x: Math.max(0, Math.floor(left - marginX)),
    y: Math.max(0, Math.floor(top - marginY)),
    width: Math.ceil(right - left + 2 * marginX),
    height: Math.ceil(bottom - top + 2 * marginY),
  };
}
