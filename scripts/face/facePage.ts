// A page that shows the default face for the README images and the screenshot tests: window.facePage lets the
// driver set FAPs, visemes and expressions and render one frame (no animation loop of its own).

import { ACESFilmicToneMapping, Color, PerspectiveCamera, SRGBColorSpace, Scene, Vector3, WebGLRenderer } from 'three';
import { Mpeg4Face, createFaceLights, createFapValues, type ExpressionName } from '../../src/index.ts';

export interface FacePage {
  /** Sets the speech FAPs (FAP number → value), a viseme and an expression, then renders one frame. */
  show(state: {
    faps?: Record<number, number>;
    viseme?: number | null;
    expression?: ExpressionName;
    intensity?: number;
    yaw?: number;
  }): void;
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
  const face = await Mpeg4Face.create({ idle: false });
  const buildMilliseconds = performance.now() - started;
  scene.add(face);
  const camera = new PerspectiveCamera(24, canvas.width / canvas.height, 0.05, 10);
  face.frameCamera(camera);
  window.facePage = {
    buildMilliseconds,
    face,
    show: ({ faps = {}, viseme = null, expression = 'neutral', intensity = 1, yaw = 0 }) => {
      const values = createFapValues();
      for (const [fap, value] of Object.entries(faps)) values[Number(fap)] = value;
      face.applyFaps(values);
      face.setViseme(viseme);
      face.setExpression(expression, expression === 'neutral' ? 0 : intensity, 0);
      face.update(0);
      face.frameCamera(camera);
      // Orbit the camera about the vertical axis through the face's origin for a three-quarter view.
      camera.position.applyAxisAngle(new Vector3(0, 1, 0), yaw);
      camera.lookAt(0, 0.025, 0.07);
      renderer.render(scene, camera);
    },
  };
}

main().catch((error: unknown) => {
  window.facePageError = String(error instanceof Error ? error.stack : error);
});
