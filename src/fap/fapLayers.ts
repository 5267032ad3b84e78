// Combines the speech FAPs, a viseme (FAP 1), an expression (FAP 2) and idle life into the one FAP frame a
// face shows, with a fixed precedence (see docs/api-face.md, "Layers and precedence"):
//
// 1. Speech: the low-level speech FAPs the speech frame drives (its mask); where it drives none, the current
//    viseme preset's value shows through (a driven low-level FAP overrides the viseme, as MPEG-4 lets
//    transmitted low-level FAPs override FAP 1). With lip coupling, an outer-lip FAP the speech frame does not
//    drive follows its driven inner-lip partner.
// 2. Expression: added on top. On the FAPs that open the mouth (jaw, vertical lips, lip push, tongue) it yields
//    to speech in proportion to how much the speech layer is moving the mouth, so that talking through a smile
//    keeps the smile's corners but not its jaw; everywhere else it adds in full.
// 3. Idle: gaze and head drift add; a blink drives each upper lid towards full closure against whatever the
//    lower lid does, so the eye shuts completely at the blink's peak whatever the expression. Idle writes no
//    mouth FAP: a blink never fights the speech.
// The caller then clamps with `constrainFaps`. Nothing here allocates per frame.

import { SpeechFaceError } from '../errors.ts';
import { EXPRESSIONS, EXPRESSION_PRESETS, expressionName, type ExpressionName } from './expressions.ts';
import {
  createFapMask,
  createFapValues,
  markDriven,
  type DrivenFaps,
  type FapMask,
  type FapValues,
} from './fapFrame.ts';
import { addPreset, type FapPreset } from './fapPreset.ts';
import { FAP_COUNT } from './fapTable.ts';
import { IdleBehaviour, type IdleOptions } from './idleBehaviour.ts';
import { coupleOuterLips } from './lipCoupling.ts';
import { addVisemeBlend, visemePreset } from './visemes.ts';

/** FAPs whose expression share yields to speech: jaw, vertical lip motion, lip push, chin, tongue. */
export const MOUTH_OPENING_FAPS: readonly number[] = [
  3, 4, 5, 8, 9, 10, 11, 14, 15, 16, 17, 18, 43, 44, 45, 46, 47, 51, 52, 55, 56, 57, 58,
];
const MOUTH_OPENING = markDriven(createFapMask(), MOUTH_OPENING_FAPS);
/** Speech activity reaches 1 when a mouth-opening speech FAP reaches this magnitude (FAP units). */
const FULL_ACTIVITY_FAP = 200;
/** Lid closure of a blink (IRISD units): upper (+ = down) + lower (+ = up) = 1024 shuts the eye. */
const SHUT_LIDS = 1024;
/** [upper lid, lower lid] FAPs of each eye. */
const LID_PAIRS: readonly (readonly [number, number])[] = [
  [19, 21],
  [20, 22],
];

/** FAP 1: two visemes (0-14) and `blend` 0..63 (63 = `first` only). */
export interface VisemeBlend {
  first: number;
  second: number;
  blend: number;
}

export interface ExpressionState {
  first: ExpressionName;
  /** 0..1 */
  firstIntensity: number;
  second: ExpressionName;
  secondIntensity: number;
}

export interface FapLayersOptions {
  /** Idle life's options, or false for none (default: idle life with its defaults). */
  idle?: IdleOptions | false;
  /** Whether outer-lip FAPs the speech frame does not drive follow their inner partners (default true). */
  lipCoupling?: boolean;
}

export class FapLayers {
  /** The latest speech frame (`setSpeech`), FAP units; only its `speechDriven` FAPs count. */
  readonly speech: FapValues = createFapValues();
  readonly speechDriven: FapMask = createFapMask();
  readonly idle: IdleBehaviour | null;
  /** Step 1 alone (speech with the viseme under it, lips coupled), from the last `compose`. */
  readonly speechPart: FapValues = createFapValues();
  /** The combined frame of the last `compose`, and which FAPs a layer drove in it. */
  readonly composed: FapValues = createFapValues();
  readonly driven: FapMask = createFapMask();

  private readonly lipCoupling: boolean;
  private hasViseme = false;
  private readonly visemeValues = createFapValues();
  private readonly visemeDriven = createFapMask();
  private readonly speechPartDriven = createFapMask();
  private readonly expressionFrom = createFapValues();
  private readonly expressionTo = createFapValues();
  private readonly expressionNow = createFapValues();
  /** The FAPs of the expressions faded from and to: both drive while the fade runs. */
  private readonly expressionFromDriven = createFapMask();
  private readonly expressionToDriven = createFapMask();
  /** Per-expression intensity (0..1) now, fading like the FAPs; indexed like EXPRESSIONS. */
  private readonly weightsFrom = new Float32Array(EXPRESSIONS.length);
  private readonly weightsTo = new Float32Array(EXPRESSIONS.length);
  private readonly weightsNow = new Float32Array(EXPRESSIONS.length);
  private readonly idleDriven = createFapMask();
  private fadeSeconds = 0;
  private fadeElapsed = 0;

  constructor(options: FapLayersOptions = {}) {
    this.idle = options.idle === false ? null : new IdleBehaviour(options.idle ?? {});
    if (this.idle) markDriven(this.idleDriven, this.idle.drivenFaps);
    this.lipCoupling = options.lipCoupling ?? true;
  }

  /**
   * Copies a speech frame in; kept until the next call. A bare `FapValues` drives every low-level FAP; a
   * `DrivenFaps` ({ values, driven }, e.g. `SpeechFace.update`'s frame) drives only the FAPs its mask marks.
   */
  setSpeech(faps: FapValues | DrivenFaps): void {
    if (faps instanceof Float32Array) {
      checkFapValues(faps);
      this.speech.set(faps);
      this.speechDriven.fill(1);
    } else {
      if (typeof faps !== 'object' || faps === null) checkFapValues(faps);
      checkFapValues(faps.values);
      checkFapMask(faps.driven);
      this.speech.set(faps.values);
      this.speechDriven.set(faps.driven);
    }
    // FAP 1 and 2 have their own layers.
    this.speech[0] = this.speech[1] = this.speech[2] = 0;
    this.speechDriven[0] = this.speechDriven[1] = this.speechDriven[2] = 0;
  }

  /** FAP 1. `null` clears it. */
  setViseme(viseme: VisemeBlend | null): void {
    if (viseme) {
      const { first, second, blend } = viseme;
      if (!Number.isFinite(blend) || blend < 0 || blend > 63) {
        throw new SpeechFaceError('INVALID_FACE_OPTIONS', `viseme blend must be 0..63, got ${blend}`);
      }
      this.visemeValues.fill(0);
      this.visemeDriven.fill(0);
      const [firstPreset, secondPreset] = [first, second].map((id) => known(() => visemePreset(id)));
      addVisemeBlend(this.visemeValues, first, second, blend);
      markPreset(this.visemeDriven, firstPreset!);
      if (blend < 63) markPreset(this.visemeDriven, secondPreset!);
    }
    this.hasViseme = viseme !== null;
  }

  /** FAP 2: fades from the current expression to this one over `fadeSeconds`. */
  setExpression(state: ExpressionState, fadeSeconds: number): void {
    const first = known(() => expressionName(state.first));
    const second = known(() => expressionName(state.second));
    for (const [label, intensity] of [
      ['intensity', state.firstIntensity],
      ['second intensity', state.secondIntensity],
    ] as const) {
      if (!Number.isFinite(intensity) || intensity < 0 || intensity > 1) {
        throw new SpeechFaceError('INVALID_FACE_OPTIONS', `expression ${label} must be 0..1, got ${intensity}`);
      }
    }
    checkSeconds('fadeSeconds', fadeSeconds);
    this.expressionFrom.set(this.expressionNow);
    const wasFading = this.fadeElapsed < this.fadeSeconds;
    for (let fap = 0; fap <= FAP_COUNT; fap++) {
      this.expressionFromDriven[fap] =
        (wasFading ? this.expressionFromDriven[fap]! : 0) | this.expressionToDriven[fap]!;
    }
    this.expressionTo.fill(0);
    this.expressionToDriven.fill(0);
    addPreset(this.expressionTo, EXPRESSION_PRESETS[first], state.firstIntensity);
    addPreset(this.expressionTo, EXPRESSION_PRESETS[second], state.secondIntensity);
    if (state.firstIntensity > 0) markPreset(this.expressionToDriven, EXPRESSION_PRESETS[first]);
    if (state.secondIntensity > 0) markPreset(this.expressionToDriven, EXPRESSION_PRESETS[second]);
    this.weightsFrom.set(this.weightsNow);
    this.weightsTo.fill(0);
    this.weightsTo[EXPRESSIONS.indexOf(first)] = state.firstIntensity;
    this.weightsTo[EXPRESSIONS.indexOf(second)]! += state.secondIntensity;
    this.fadeSeconds = fadeSeconds;
    this.fadeElapsed = 0;
    if (fadeSeconds === 0) {
      this.expressionNow.set(this.expressionTo);
      this.weightsNow.set(this.weightsTo);
    }
  }

  /** Advances fades and idle life by `deltaTime` seconds and returns the combined frame (`composed`). */
  compose(deltaTime: number): FapValues {
    checkSeconds('deltaTime', deltaTime);
    const fading = this.fadeElapsed < this.fadeSeconds;
    this.advanceExpression(deltaTime);
    this.idle?.update(deltaTime);
    this.composeSpeech();
    const out = this.composed;
    const driven = this.driven;
    out.set(this.speechPart);
    driven.set(this.speechPartDriven);
    let activity = 0;
    for (const fap of MOUTH_OPENING_FAPS) activity = Math.max(activity, Math.abs(out[fap]!) / FULL_ACTIVITY_FAP);
    const expressionShare = 1 - Math.min(1, activity);
    for (let fap = 3; fap <= FAP_COUNT; fap++) {
      const expression = this.expressionNow[fap]!;
      out[fap] = out[fap]! + (MOUTH_OPENING[fap] ? expression * expressionShare : expression);
      driven[fap] = driven[fap]! | this.expressionToDriven[fap]! | (fading ? this.expressionFromDriven[fap]! : 0);
    }
    if (this.idle) {
      for (let fap = 3; fap <= FAP_COUNT; fap++) {
        if (!this.idleDriven[fap]) continue;
        out[fap] = out[fap]! + this.idle.values[fap]!;
        driven[fap] = 1;
      }
      const closure = this.idle.blinkClosure;
      if (closure > 0) {
        for (const [upper, lower] of LID_PAIRS)
          out[upper] = out[upper]! + closure * (SHUT_LIDS - out[upper]! - out[lower]!);
      }
    }
    out[0] = out[1] = out[2] = 0;
    return out;
  }

  /** Each expression's intensity now (0..1), after fading: for avatars whose expressions are presets (VRM). */
  expressionWeight(expression: ExpressionName): number {
    return this.weightsNow[EXPRESSIONS.indexOf(expression)]!;
  }

  /** Step 1: the driven speech FAPs over the viseme, then the outer lips coupled to the inner ones. */
  private composeSpeech(): void {
    const part = this.speechPart;
    const partDriven = this.speechPartDriven;
    for (let fap = 1; fap <= FAP_COUNT; fap++) {
      const bySpeech = this.speechDriven[fap] === 1;
      const byViseme = this.hasViseme && this.visemeDriven[fap] === 1;
      part[fap] = bySpeech ? this.speech[fap]! : byViseme ? this.visemeValues[fap]! : 0;
      partDriven[fap] = bySpeech || byViseme ? 1 : 0;
    }
    if (this.lipCoupling) coupleOuterLips(part, this.speechDriven, partDriven);
  }

  private advanceExpression(deltaTime: number): void {
    if (this.fadeElapsed >= this.fadeSeconds) {
      this.expressionNow.set(this.expressionTo);
      this.weightsNow.set(this.weightsTo);
      return;
    }
    this.fadeElapsed = Math.min(this.fadeSeconds, this.fadeElapsed + deltaTime);
    const t = this.fadeElapsed / this.fadeSeconds;
    const eased = t * t * (3 - 2 * t);
    for (let i = 0; i < this.weightsNow.length; i++) {
      this.weightsNow[i] = this.weightsFrom[i]! + (this.weightsTo[i]! - this.weightsFrom[i]!) * eased;
    }
    for (let fap = 0; fap <= FAP_COUNT; fap++) {
      this.expressionNow[fap] =
        this.expressionFrom[fap]! + (this.expressionTo[fap]! - this.expressionFrom[fap]!) * eased;
    }
  }
}

/** Marks the FAPs a preset sets. */
function markPreset(mask: FapMask, preset: FapPreset): void {
  for (const fap of Object.keys(preset)) mask[Number(fap)] = 1;
}

/** Runs a viseme or expression look-up, turning its RangeError into a typed error. */
export function known<T>(lookUp: () => T): T {
  try {
    return lookUp();
  } catch (error) {
    throw new SpeechFaceError('UNKNOWN_VISEME_OR_EXPRESSION', (error as Error).message);
  }
}

function checkSeconds(name: string, seconds: number): void {
  if (!Number.isFinite(seconds) || seconds < 0) {
    throw new SpeechFaceError(
      'INVALID_FACE_OPTIONS',
      `${name} must be a finite number of seconds >= 0, got ${seconds}`,
    );
  }
}

/** Throws a SpeechFaceError unless `values` is a Float32Array of 69 (FAP_COUNT + 1). */
export function checkFapValues(values: unknown): asserts values is FapValues {
  if (!(values instanceof Float32Array) || values.length !== FAP_COUNT + 1) {
    const what = values instanceof Float32Array ? `a Float32Array of ${values.length}` : describe(values);
    throw new SpeechFaceError(
      'INVALID_FAP_VALUES',
      `expected a Float32Array of ${FAP_COUNT + 1} FAP values (or { values, driven }), got ${what}`,
    );
  }
}

/** Throws a SpeechFaceError unless `mask` is a Uint8Array of 69 (FAP_COUNT + 1). */
export function checkFapMask(mask: unknown): asserts mask is FapMask {
  if (!(mask instanceof Uint8Array) || mask.length !== FAP_COUNT + 1) {
    const what = mask instanceof Uint8Array ? `a Uint8Array of ${mask.length}` : describe(mask);
    throw new SpeechFaceError(
      'INVALID_FAP_VALUES',
      `expected 'driven' to be a Uint8Array of ${FAP_COUNT + 1} (createFapMask()), got ${what}`,
    );
  }
}

function describe(value: unknown): string {
  return value === null ? 'null' : value instanceof Object ? value.constructor.name : typeof value;
}

export { EXPRESSIONS };
