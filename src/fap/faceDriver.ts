// The one FAP-driving core behind every face: it takes speech frames, visemes and expressions, adds idle life,
// couples the lips, applies the limits and hands the result to a thin target (the default MPEG-4 head, a
// morph/bone avatar, or anything a user writes against `FaceTarget`). See docs/api-face.md.

import { SpeechFaceError } from '../errors.ts';
import type { ExpressionName } from './expressions.ts';
import type { DrivenFaps, FapMask, FapValues } from './fapFrame.ts';
import { FapLayers, known, type FapLayersOptions } from './fapLayers.ts';
import { constrainFaps, type LipClearance } from './fapLimits.ts';
import { validateIdleOptions, type IdleOptions } from './idleBehaviour.ts';
import { visemeId, type VisemeName } from './visemes.ts';

/** What a target is given every `update`: the frame to show, after layering, lip coupling and limits. */
export interface ComposedFaps {
  /** `[69]` FAP units, indexed by FAP number: every layer combined and clamped. */
  readonly values: Readonly<FapValues>;
  /** `[69]`: 1 where a layer (speech, viseme, expression, idle) drives the FAP this frame. */
  readonly driven: Readonly<FapMask>;
  /** `[69]` FAP units: the speech layer alone (speech with the viseme under it, lips coupled), not clamped. */
  readonly speech: Readonly<FapValues>;
  /** Each expression's intensity now, 0..1, after its fade: for avatars whose expressions are presets. */
  expressionWeight(expression: ExpressionName): number;
}

/** Something a `FaceDriver` can show FAPs on. */
export interface FaceTarget {
  /** The neutral lip geometry for the no-crossing limit; `DEFAULT_LIP_CLEARANCE` when absent. */
  readonly lipClearance?: LipClearance;
  /** Shows one frame; called once per `FaceDriver.update`. The frame is reused: copy what you keep. */
  apply(frame: ComposedFaps): void;
  /** Releases what the target holds; called once, by `FaceDriver.dispose`. */
  dispose?(): void;
}

export interface FaceDriverOptions {
  /** Idle life (blinks, saccades, head motion): true (default), false, or its options. */
  idle?: boolean | IdleOptions;
  /**
   * 'auto' (default): an outer-lip FAP (51-60) the speech frame does not drive follows its inner partner (4-13),
   * as Xface does, so a source that drives one lip contour moves both. 'none': values as given.
   */
  lipCoupling?: 'auto' | 'none';
}

/**
 * MPEG-4 neutral lips, in MNS FAP units (1024 = MNS0): the inner contours touch, and each outer contour may move
 * 240 (upper) / 300 (lower) towards its inner one, about the default face's lip heights. For targets that do not
 * measure their own.
 */
export const DEFAULT_LIP_CLEARANCE: LipClearance = { innerGap: 0, upperCompression: 240, lowerCompression: 300 };

const LIP_COUPLINGS = ['auto', 'none'] as const;

type Lifecycle = 'ready' | 'disposed';

export class FaceDriver {
  private readonly layers: FapLayers;
  private readonly frame: ComposedFaps;
  private readonly lipClearance: LipClearance;
  private state: Lifecycle = 'ready';

  /** Drives `target`; options are checked here and bad ones throw INVALID_FACE_OPTIONS. */
  constructor(
    readonly target: FaceTarget,
    options: FaceDriverOptions = {},
  ) {
    this.layers = new FapLayers(checkFaceDriverOptions(options));
    this.lipClearance = target.lipClearance ?? DEFAULT_LIP_CLEARANCE;
    const layers = this.layers;
    this.frame = {
      values: layers.composed,
      driven: layers.driven,
      speech: layers.speechPart,
      expressionWeight: (expression) => layers.expressionWeight(expression),
    };
  }

  /**
   * The speech layer, copied and kept until the next call: a bare `FapValues` (Float32Array of 69, FAP units)
   * drives every low-level FAP; a `{ values, driven }` frame (what `SpeechFace.update` returns) drives the FAPs
   * its mask marks, and a viseme shows through the others.
   */
  applyFaps(faps: FapValues | DrivenFaps): void {
    this.assertReady('applyFaps');
    this.layers.setSpeech(faps);
  }

  /** FAP 1 with one viseme (0-14 or its name) at `intensity` 0..1; `null` clears it. */
  setViseme(viseme: number | VisemeName | null, intensity = 1): void {
    this.assertReady('setViseme');
    if (viseme === null) return this.layers.setViseme(null);
    checkUnitInterval('viseme intensity', intensity);
    this.layers.setViseme({ first: known(() => visemeId(viseme)), second: 0, blend: intensity * 63 });
  }

  /** FAP 1's blend of two visemes: `blend` 0..63, 63 = `first` only. */
  setVisemeBlend(first: number | VisemeName, second: number | VisemeName, blend: number): void {
    this.assertReady('setVisemeBlend');
    this.layers.setViseme({ first: known(() => visemeId(first)), second: known(() => visemeId(second)), blend });
  }

  /** FAP 2 with one expression (name or 0-6) at `intensity` 0..1, fading over `fadeSeconds`. */
  setExpression(expression: ExpressionName | number, intensity = 1, fadeSeconds = 0.3): void {
    this.setExpressionBlend(expression, intensity, 'neutral', 0, fadeSeconds);
  }

  /** FAP 2's blend of two expressions, intensities 0..1 each, fading over `fadeSeconds`. */
  setExpressionBlend(
    first: ExpressionName | number,
    firstIntensity: number,
    second: ExpressionName | number,
    secondIntensity: number,
    fadeSeconds = 0.3,
  ): void {
    this.assertReady('setExpressionBlend');
    // FapLayers resolves numbers and names (expressionName), so both are accepted here.
    this.layers.setExpression(
      { first: first as ExpressionName, firstIntensity, second: second as ExpressionName, secondIntensity },
      fadeSeconds,
    );
  }

  /** Advances idle life and fades by `deltaTime` seconds, combines the layers, limits them, shows the target. */
  update(deltaTime: number): void {
    this.assertReady('update');
    constrainFaps(this.layers.compose(deltaTime), this.lipClearance);
    this.target.apply(this.frame);
  }

  /** The FAP frame shown at the last `update`, after layering and limits (`[69]`, read-only, reused). */
  get faps(): Readonly<FapValues> {
    return this.frame.values;
  }

  /** Which FAPs a layer drove at the last `update` (`[69]`, read-only, reused). */
  get driven(): Readonly<FapMask> {
    return this.frame.driven;
  }

  get disposed(): boolean {
    return this.state === 'disposed';
  }

  /** Releases the target; the driver cannot be used afterwards (FACE_DISPOSED). Calling it again does nothing. */
  dispose(): void {
    if (this.state === 'disposed') return;
    this.state = 'disposed';
    this.target.dispose?.();
  }

  private assertReady(method: string): void {
    if (this.state === 'disposed')
      throw new SpeechFaceError('FACE_DISPOSED', `${method}() on a face that was disposed`);
  }
}

/**
 * Checks a face's common options (throws INVALID_FACE_OPTIONS naming the bad one) and returns them as the layers
 * take them. Faces call it before building anything costly.
 */
export function checkFaceDriverOptions(options: FaceDriverOptions): FapLayersOptions {
  checkOptionsObject(options);
  const idle = options.idle ?? true;
  if (typeof idle !== 'boolean') validateIdleOptions(idle);
  const lipCoupling = checkOneOf('lipCoupling', options.lipCoupling ?? 'auto', LIP_COUPLINGS);
  return { idle: idle === false ? false : idle === true ? {} : idle, lipCoupling: lipCoupling === 'auto' };
}

/** Throws INVALID_FACE_OPTIONS unless `options` is an object. */
export function checkOptionsObject(options: unknown): asserts options is object {
  if (typeof options !== 'object' || options === null) {
    throw new SpeechFaceError('INVALID_FACE_OPTIONS', `options must be an object, got ${String(options)}`);
  }
}

/** Returns `value` if it is one of `allowed`, else throws INVALID_FACE_OPTIONS naming the option. */
export function checkOneOf<T extends string>(name: string, value: unknown, allowed: readonly T[]): T {
  if (!(allowed as readonly unknown[]).includes(value)) {
    const choices = allowed.map((choice) => `'${choice}'`).join(', ');
    throw new SpeechFaceError('INVALID_FACE_OPTIONS', `${name} must be one of ${choices}, got ${String(value)}`);
  }
  return value as T;
}

function checkUnitInterval(name: string, value: number): void {
  if (!Number.isFinite(value) || value < 0 || value > 1) {
    throw new SpeechFaceError('INVALID_FACE_OPTIONS', `${name} must be 0..1, got ${value}`);
  }
}
