// The default MPEG-4 face as a three.js Object3D: add it to your scene, feed it FAP frames, call update().

import { Group, PerspectiveCamera, Vector3, type ColorRepresentation } from 'three';
import { EXPRESSIONS, type ExpressionName } from '../fap/expressions.ts';
import { SpeechFaceError } from '../errors.ts';
import { createFapValues, type FapValues } from '../fap/fapFrame.ts';
import { FapLayers, checkFapValues } from '../fap/fapLayers.ts';
import { constrainFaps } from '../fap/fapLimits.ts';
import { validateIdleOptions, type IdleOptions } from '../fap/idleBehaviour.ts';
import { visemeId, type VisemeName } from '../fap/visemes.ts';
import { createFaceMaterials, type FaceMaterials } from './faceMaterials.ts';
import { buildFaceRig, type FaceRig } from './faceRig.ts';
import type { Fapu0 } from './fapu.ts';

/** The mesh is built in cm; the Object3D is in metres, as three.js scenes usually are. */
const METRES_PER_CM = 0.01;

export interface Mpeg4FaceOptions {
  /** Idle life (blinks, saccades, head motion): true (default), false, or its options. */
  idle?: boolean | IdleOptions;
  /**
   * 'auto' (default): an outer-lip FAP (51-60) that is exactly 0 takes its inner partner's value (4-13), as
   * Xface does, so a source that drives one lip contour moves both. 'none': values as given.
   */
  lipCoupling?: 'auto' | 'none';
  /**
   * Lip FAP displacement fields: 'hand' (default), the hand-tuned falloffs, or 'data' (experimental), regressed
   * from tracked GRID s1 video inside the hand-tuned regions. The data fields reproduce tracked lip shapes
   * (val R² 0.977 on the lip landmarks) when the FAPs move together as in real speech, but single FAPs or
   * hand-made presets (visemes, expressions) bring out cross-axis terms that fold the lips.
   */
  fields?: 'data' | 'hand';
  skinColor?: ColorRepresentation;
  lipColor?: ColorRepresentation;
  irisColor?: ColorRepresentation;
  hairColor?: ColorRepresentation;
  clothesColor?: ColorRepresentation;
}

type Lifecycle = 'ready' | 'disposed';

export class Mpeg4Face extends Group {
  /** FAPU0 of the neutral face, metres. */
  readonly fapu: Fapu0;
  /** The rig inside (meshes, bones, morph targets); lengths in cm. For tests and advanced use. */
  readonly rig: FaceRig;
  private readonly fapLayers: FapLayers;
  private readonly materials: FaceMaterials;
  private readonly lipCoupling: 'auto' | 'none';
  private readonly applied = createFapValues();
  private state: Lifecycle = 'ready';

  /** Builds the face (in code, no asset to fetch; about 50 ms). */
  static async create(options: Mpeg4FaceOptions = {}): Promise<Mpeg4Face> {
    return new Mpeg4Face(options);
  }

  private constructor(options: Mpeg4FaceOptions) {
    super();
    if (typeof options !== 'object' || options === null) {
      throw new SpeechFaceError('INVALID_FACE_OPTIONS', `options must be an object, got ${String(options)}`);
    }
    const idle = options.idle ?? true;
    if (typeof idle !== 'boolean') validateIdleOptions(idle);
    const lipCoupling = options.lipCoupling ?? 'auto';
    if (lipCoupling !== 'auto' && lipCoupling !== 'none') {
      throw new SpeechFaceError(
        'INVALID_FACE_OPTIONS',
        `lipCoupling must be 'auto' or 'none', got ${String(lipCoupling)}`,
      );
    }
    const fields = options.fields ?? 'hand';
    if (fields !== 'data' && fields !== 'hand') {
      throw new SpeechFaceError('INVALID_FACE_OPTIONS', `fields must be 'data' or 'hand', got ${String(fields)}`);
    }
    this.name = 'Mpeg4Face';
    this.lipCoupling = lipCoupling;
    this.materials = createFaceMaterials(options);
    this.rig = buildFaceRig(this.materials, fields);
    this.fapLayers = new FapLayers(idle === false ? false : idle === true ? {} : idle);
    // Origin at FDP 7.1 (the top of the spine), so the face rotates about its own origin.
    this.rig.root.position.set(...(this.rig.layout.spineTop.map((v) => -v) as [number, number, number]));
    const scaled = new Group();
    scaled.scale.setScalar(METRES_PER_CM);
    scaled.add(this.rig.root);
    this.add(scaled);
    const cm = this.rig.fapu;
    this.fapu = {
      IRISD0: cm.IRISD0 * METRES_PER_CM,
      ES0: cm.ES0 * METRES_PER_CM,
      ENS0: cm.ENS0 * METRES_PER_CM,
      MNS0: cm.MNS0 * METRES_PER_CM,
      MW0: cm.MW0 * METRES_PER_CM,
    };
    this.update(0);
  }

  /** The speech layer: a FAP frame (Float32Array of 69, FAP units), copied; kept until the next call. */
  applyFaps(values: FapValues): void {
    this.assertReady();
    checkFapValues(values);
    this.fapLayers.setSpeech(values);
  }

  /** FAP 1 with one viseme (0-14 or its name) at `intensity` 0..1; `null` clears it. */
  setViseme(viseme: number | VisemeName | null, intensity = 1): void {
    this.assertReady();
    if (viseme === null) return this.fapLayers.setViseme(null);
    if (!Number.isFinite(intensity) || intensity < 0 || intensity > 1) {
      throw new SpeechFaceError('INVALID_FACE_OPTIONS', `viseme intensity must be 0..1, got ${intensity}`);
    }
    this.fapLayers.setViseme({ first: this.visemeNumber(viseme), second: 0, blend: intensity * 63 });
  }

  /** FAP 1's blend of two visemes: `blend` 0..63, 63 = `first` only. */
  setVisemeBlend(first: number | VisemeName, second: number | VisemeName, blend: number): void {
    this.assertReady();
    this.fapLayers.setViseme({ first: this.visemeNumber(first), second: this.visemeNumber(second), blend });
  }

  /** FAP 2 with one expression at `intensity` 0..1, fading over `fadeSeconds`. */
  setExpression(expression: ExpressionName | number, intensity = 1, fadeSeconds = 0.3): void {
    this.setExpressionBlend(expression, intensity, 'neutral', 0, fadeSeconds);
  }

  /** FAP 2's blend of two expressions, intensities 0..1 each. */
  setExpressionBlend(
    first: ExpressionName | number,
    firstIntensity: number,
    second: ExpressionName | number,
    secondIntensity: number,
    fadeSeconds = 0.3,
  ): void {
    this.assertReady();
    const name = (value: ExpressionName | number): ExpressionName => {
      if (typeof value === 'number') {
        const found = EXPRESSIONS[value];
        if (!Number.isInteger(value) || !found) {
          throw new SpeechFaceError('UNKNOWN_VISEME_OR_EXPRESSION', `expression ${value} does not exist`);
        }
        return found;
      }
      return value;
    };
    this.fapLayers.setExpression(
      { first: name(first), firstIntensity, second: name(second), secondIntensity },
      fadeSeconds,
    );
  }

  /** Advances idle life and fades by `deltaTime` seconds, combines the layers and deforms the face. */
  update(deltaTime: number): void {
    this.assertReady();
    const composed = this.fapLayers.compose(deltaTime);
    this.applied.set(composed);
    if (this.lipCoupling === 'auto') {
      for (let inner = 4; inner <= 13; inner++) {
        if (this.applied[inner + 47] === 0) this.applied[inner + 47] = this.applied[inner]!;
      }
    }
    constrainFaps(this.applied, this.rig.lipClearance);
    this.rig.apply(this.applied);
  }

  /** The FAP frame applied at the last `update`, after layering and limits (read-only view). */
  get faps(): Readonly<FapValues> {
    return this.applied;
  }

  /** Points `camera` at the face from the front, at `distanceMetres`, framing the head and the neck. */
  frameCamera(camera: PerspectiveCamera, distanceMetres = 0.8): void {
    this.updateWorldMatrix(true, false);
    // Between the eyes and the chin, in front of the spine: the face's visual centre.
    const target = this.localToWorld(new Vector3(0, 0.025, 0.07));
    const eye = this.localToWorld(new Vector3(0, 0.035, 0.07 + distanceMetres));
    camera.position.copy(eye);
    camera.lookAt(target);
    camera.updateProjectionMatrix();
  }

  /** Frees the geometries and materials. The face cannot be used afterwards. */
  override dispose(): void {
    if (this.state === 'disposed') return;
    this.state = 'disposed';
    this.rig.dispose();
    this.materials.dispose();
    this.removeFromParent();
  }

  private visemeNumber(viseme: number | VisemeName): number {
    try {
      return visemeId(viseme);
    } catch (error) {
      throw new SpeechFaceError('UNKNOWN_VISEME_OR_EXPRESSION', (error as Error).message);
    }
  }

  private assertReady(): void {
    if (this.state === 'disposed') throw new SpeechFaceError('FACE_DISPOSED', 'this Mpeg4Face was disposed');
  }
}
