// The default MPEG-4 face as a three.js Object3D: add it to your scene, feed it FAP frames, call update(). The
// layering, coupling, limits and checks are the shared FaceDriver's; this file only builds the head and shows it.

import { Group, PerspectiveCamera, Vector3, type ColorRepresentation } from 'three';
import {
  FaceDriver,
  checkFaceDriverOptions,
  checkOneOf,
  type FaceDriverOptions,
  type FaceTarget,
} from '../fap/faceDriver.ts';
import type { FapMask, FapValues } from '../fap/fapFrame.ts';
import { createFaceMaterials } from './faceMaterials.ts';
import { loadDataFapFields, type DataFapFields, type FieldSource } from './fapFields.ts';
import { buildFaceRig, type FaceRig } from './faceRig.ts';
import type { Fapu0 } from './fapu.ts';

/** The mesh is built in cm; the Object3D is in metres, as three.js scenes usually are. */
const METRES_PER_CM = 0.01;

const FIELD_SOURCES: readonly FieldSource[] = ['hand', 'data'];

export interface Mpeg4FaceOptions extends FaceDriverOptions {
  /**
   * Lip FAP displacement fields: 'hand' (default), the hand-tuned falloffs, or 'data' (experimental), regressed
   * from tracked GRID s1 video inside the hand-tuned regions, loaded (about 140 KB) only when asked for. The data
   * fields reproduce tracked lip shapes (val R² 0.977 on the lip landmarks) when the FAPs move together as in real
   * speech, but single FAPs or hand-made presets (visemes, expressions) bring out cross-axis terms that fold the lips.
   */
  fields?: FieldSource;
  skinColor?: ColorRepresentation;
  lipColor?: ColorRepresentation;
  irisColor?: ColorRepresentation;
  hairColor?: ColorRepresentation;
  clothesColor?: ColorRepresentation;
}

export class Mpeg4Face extends Group {
  /** FAPU0 of the neutral face, metres (the Object3D's unit). */
  readonly fapuMetres: Fapu0;
  /** The rig inside (meshes, bones, morph targets); lengths in cm (`rig.fapuCm`). For tests and advanced use. */
  readonly rig: FaceRig;
  /** The core that layers, couples, limits and shows the FAPs (the methods below forward to it). */
  readonly driver: FaceDriver;

  /** Builds the face (in code, about 50 ms; `fields: 'data'` first loads its fields module). */
  static async create(options: Mpeg4FaceOptions = {}): Promise<Mpeg4Face> {
    checkFaceDriverOptions(options);
    const fields = checkOneOf('fields', options.fields ?? 'hand', FIELD_SOURCES);
    return new Mpeg4Face(options, fields === 'data' ? await loadDataFapFields() : null);
  }

  private constructor(options: Mpeg4FaceOptions, dataFields: DataFapFields | null) {
    super();
    this.name = 'Mpeg4Face';
    const materials = createFaceMaterials(options);
    const rig = buildFaceRig(materials, dataFields);
    this.rig = rig;
    const target: FaceTarget = {
      lipClearance: rig.lipClearance,
      apply: (frame) => rig.apply(frame.values),
      dispose: () => {
        rig.dispose();
        materials.dispose();
      },
    };
    this.driver = new FaceDriver(target, options);
    // Origin at FDP 7.1 (the top of the spine), so the face rotates about its own origin.
    this.rig.root.position.set(...(this.rig.layout.spineTop.map((v) => -v) as [number, number, number]));
    const scaled = new Group();
    scaled.scale.setScalar(METRES_PER_CM);
    scaled.add(this.rig.root);
    this.add(scaled);
    const cm = this.rig.fapuCm;
    this.fapuMetres = {
      IRISD0: cm.IRISD0 * METRES_PER_CM,
      ES0: cm.ES0 * METRES_PER_CM,
      ENS0: cm.ENS0 * METRES_PER_CM,
      MNS0: cm.MNS0 * METRES_PER_CM,
      MW0: cm.MW0 * METRES_PER_CM,
    };
    this.update(0);
  }

  /** The speech layer: see `FaceDriver.applyFaps`. */
  applyFaps(...args: Parameters<FaceDriver['applyFaps']>): void {
    this.driver.applyFaps(...args);
  }

  /** FAP 1: see `FaceDriver.setViseme`. */
  setViseme(...args: Parameters<FaceDriver['setViseme']>): void {
    this.driver.setViseme(...args);
  }

  /** FAP 1's blend: see `FaceDriver.setVisemeBlend`. */
  setVisemeBlend(...args: Parameters<FaceDriver['setVisemeBlend']>): void {
    this.driver.setVisemeBlend(...args);
  }

  /** FAP 2: see `FaceDriver.setExpression`. */
  setExpression(...args: Parameters<FaceDriver['setExpression']>): void {
    this.driver.setExpression(...args);
  }

  /** FAP 2's blend: see `FaceDriver.setExpressionBlend`. */
  setExpressionBlend(...args: Parameters<FaceDriver['setExpressionBlend']>): void {
    this.driver.setExpressionBlend(...args);
  }

  /** Advances idle life and fades by `deltaTime` seconds, combines the layers and deforms the face. */
  update(deltaTime: number): void {
    this.driver.update(deltaTime);
  }

  /** The FAP frame applied at the last `update`, after layering and limits (`[69]`, read-only, reused). */
  get faps(): Readonly<FapValues> {
    return this.driver.faps;
  }

  /** Which FAPs a layer drove at the last `update` (`[69]`, read-only, reused). */
  get driven(): Readonly<FapMask> {
    return this.driver.driven;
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

  /**
   * Frees the geometries and materials, takes the face out of its parent and fires three.js's 'dispose' event.
   * The face cannot be used afterwards (FACE_DISPOSED); calling it again does nothing.
   */
  override dispose(): void {
    if (this.driver.disposed) return;
    this.driver.dispose();
    this.removeFromParent();
    super.dispose();
  }
}
