// The element's own three.js view: a renderer on its canvas, a scene with the face lights, a camera framed on the
// face, sized to the canvas's CSS box. Nothing here runs a loop: the element's FrameLoop calls render().
import { PerspectiveCamera, Scene, WebGLRenderer } from 'three';
import { SpeechFaceError } from '../errors.ts';
import { createFaceLights } from '../face/faceLights.ts';
import type { ElementFace } from './elementFace.ts';

/** Vertical field of view, degrees (a portrait lens: little perspective distortion on a face). */
const FIELD_OF_VIEW_DEG = 25;
/** The most device pixels per CSS pixel rendered (a phone's 3× costs 9× the fill for little gain). */
const MAX_PIXEL_RATIO = 2;

export class FaceView {
  readonly renderer: WebGLRenderer;
  readonly scene = new Scene();
  readonly camera = new PerspectiveCamera(FIELD_OF_VIEW_DEG, 1, 0.01, 10);
  private face: ElementFace | undefined;

  /** Throws WEBGL_UNAVAILABLE when the canvas gives no WebGL 2 context (WebGL off, blocked, or not in the browser). */
  constructor(canvas: HTMLCanvasElement) {
    try {
      this.renderer = new WebGLRenderer({ canvas, antialias: true, alpha: true });
    } catch (error) {
      const reason = error instanceof Error ? error.message : String(error);
      throw new SpeechFaceError(
        'WEBGL_UNAVAILABLE',
        `<speech-face> could not create a WebGL 2 context on its canvas (${reason}); the face is not drawn`,
        { cause: error },
      );
    }
    this.scene.add(createFaceLights());
  }

  /** Shows `face` instead of the one before (which the caller disposes). */
  show(face: ElementFace | undefined): void {
    if (this.face) this.scene.remove(this.face.object);
    this.face = face;
    if (face) {
      this.scene.add(face.object);
      face.frame(this.camera);
    }
  }

  /** The canvas's CSS size in pixels; the drawing buffer follows at the device pixel ratio. */
  setSize(widthCssPx: number, heightCssPx: number, devicePixelRatio: number): void {
    if (!(widthCssPx > 0 && heightCssPx > 0)) return;
    this.renderer.setPixelRatio(Math.min(MAX_PIXEL_RATIO, devicePixelRatio || 1));
    this.renderer.setSize(widthCssPx, heightCssPx, false); // false: CSS sizes the canvas, not three.js
    this.camera.aspect = widthCssPx / heightCssPx;
    this.camera.updateProjectionMatrix();
    this.face?.frame(this.camera);
  }

  render(): void {
    this.renderer.render(this.scene, this.camera);
  }

  /** Frees the renderer and its WebGL context (the face is the caller's to dispose). */
  dispose(): void {
    this.show(undefined);
    this.renderer.dispose();
    this.renderer.forceContextLoss();
  }
}
