// Combines the speech FAPs, a viseme (FAP 1), an expression (FAP 2) and idle life into the one FAP frame a
// face shows, with a fixed precedence (see docs/api-face.md, "Layers and precedence"):
//
// 1. Speech: the low-level speech FAPs; where one is 0, the current viseme preset's value shows through (a
//    non-zero low-level FAP overrides the viseme, as MPEG-4 lets low-level FAPs override FAP 1).
// 2. Expression: added on top. On the FAPs that open the mouth (jaw, vertical lips, lip push, tongue) it yields
//    to speech in proportion to how much the speech layer is moving the mouth, so that talking through a smile
//    keeps the smile's corners but not its jaw; everywhere else it adds in full.
// 3. Idle: gaze and head drift add; a blink drives each upper lid towards full closure against whatever the
//    lower lid does, so the eye shuts completely at the blink's peak whatever the expression. Idle writes no
//    mouth FAP: a blink never fights the speech.
// The caller then clamps with `constrainFaps`.

import { EXPRESSIONS, EXPRESSION_PRESETS, expressionName, type ExpressionName } from './expressions.ts';
import { SpeechFaceError } from '../errors.ts';
import { createFapValues, type FapValues } from './fapFrame.ts';
import { addPreset } from './fapPreset.ts';
import { FAP_COUNT } from './fapTable.ts';
import { IdleBehaviour, type IdleOptions } from './idleBehaviour.ts';
import { addVisemeBlend } from './visemes.ts';

/** FAPs whose expression share yields to speech: jaw, vertical lip motion, lip push, chin, tongue. */
export const MOUTH_OPENING_FAPS: readonly number[] = [
  3, 4, 5, 8, 9, 10, 11, 14, 15, 16, 17, 18, 43, 44, 45, 46, 47, 51, 52, 55, 56, 57, 58,
];
/** Speech activity reaches 1 when a mouth-opening speech FAP reaches this magnitude (FAP units). */
const FULL_ACTIVITY_FAP = 200;

export interface ExpressionState {
  first: ExpressionName;
  /** 0..1 */
  firstIntensity: number;
  second: ExpressionName;
  secondIntensity: number;
}

export class FapLayers {
  /** The latest speech frame (`setSpeech`), FAP units. */
  readonly speech: FapValues = createFapValues();
  readonly idle: IdleBehaviour | null;
  private viseme: { first: number; second: number; blend: number } | null = null;
  private readonly visemeValues = createFapValues();
  private readonly expressionFrom = createFapValues();
  private readonly expressionTo = createFapValues();
  private readonly expressionNow = createFapValues();
  /** Per-expression intensity (0..1) now, fading like the FAPs; indexed like EXPRESSIONS. */
  private readonly weightsFrom = new Float32Array(EXPRESSIONS.length);
  private readonly weightsTo = new Float32Array(EXPRESSIONS.length);
  private readonly weightsNow = new Float32Array(EXPRESSIONS.length);
  /** Step 1 alone (speech with the viseme under it), from the last `compose`. */
  readonly speechPart: FapValues = createFapValues();
  private fadeSeconds = 0;
  private fadeElapsed = 0;
  private readonly composed = createFapValues();

  constructor(idle: IdleOptions | false = {}) {
    this.idle = idle === false ? null : new IdleBehaviour(idle);
  }

  /** Copies a speech frame in (FAP units, indexed by FAP number); kept until the next call. */
  setSpeech(values: FapValues): void {
    checkFapValues(values);
    this.speech.set(values);
    this.speech[0] = this.speech[1] = this.speech[2] = 0;
  }

  /** FAP 1: `blend` 0..63 (63 = `first` only). `null` clears it. */
  setViseme(viseme: { first: number; second: number; blend: number } | null): void {
    if (viseme) {
      this.visemeValues.fill(0);
      try {
        addVisemeBlend(this.visemeValues, viseme.first, viseme.second, viseme.blend);
      } catch (error) {
        throw new SpeechFaceError('UNKNOWN_VISEME_OR_EXPRESSION', (error as Error).message);
      }
    }
    this.viseme = viseme;
  }

  /** FAP 2: fades from the current expression to this one over `fadeSeconds`. */
  setExpression(state: ExpressionState, fadeSeconds: number): void {
    let first: ExpressionName;
    let second: ExpressionName;
    try {
      first = expressionName(state.first);
      second = expressionName(state.second);
    } catch (error) {
      throw new SpeechFaceError('UNKNOWN_VISEME_OR_EXPRESSION', (error as Error).message);
    }
    for (const [label, intensity] of [
      ['intensity', state.firstIntensity],
      ['second intensity', state.secondIntensity],
    ] as const) {
      if (!Number.isFinite(intensity) || intensity < 0 || intensity > 1) {
        throw new SpeechFaceError('INVALID_FACE_OPTIONS', `expression ${label} must be 0..1, got ${intensity}`);
      }
    }
    if (!Number.isFinite(fadeSeconds) || fadeSeconds < 0) {
      throw new SpeechFaceError('INVALID_FACE_OPTIONS', `fadeSeconds must be a finite number >= 0, got ${fadeSeconds}`);
    }
    this.expressionFrom.set(this.expressionNow);
    this.expressionTo.fill(0);
    addPreset(this.expressionTo, EXPRESSION_PRESETS[first], state.firstIntensity);
    addPreset(this.expressionTo, EXPRESSION_PRESETS[second], state.secondIntensity);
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

  /** Advances fades and idle life by `deltaTime` seconds and returns the combined frame (owned by the layers). */
  compose(deltaTime: number): FapValues {
    if (!Number.isFinite(deltaTime) || deltaTime < 0) {
      throw new SpeechFaceError(
        'INVALID_FACE_OPTIONS',
        `deltaTime must be a finite number of seconds >= 0, got ${deltaTime}`,
      );
    }
    this.advanceExpression(deltaTime);
    this.idle?.update(deltaTime);
    const out = this.composed;
    let activity = 0;
    for (let fap = 1; fap <= FAP_COUNT; fap++) {
      const speech = this.speech[fap]!;
      out[fap] = speech !== 0 || !this.viseme ? speech : this.visemeValues[fap]!;
    }
    this.speechPart.set(out);
    for (const fap of MOUTH_OPENING_FAPS) activity = Math.max(activity, Math.abs(out[fap]!) / FULL_ACTIVITY_FAP);
    activity = Math.min(1, activity);
    const expressionShare = 1 - activity;
    const mouth = new Set(MOUTH_OPENING_FAPS);
    for (let fap = 3; fap <= FAP_COUNT; fap++) {
      const expression = this.expressionNow[fap]!;
      out[fap] = out[fap]! + (mouth.has(fap) ? expression * expressionShare : expression);
    }
    if (this.idle) {
      for (const fap of [19, 20, 23, 24, 25, 26, 48, 49, 50]) out[fap] = out[fap]! + this.idle.values[fap]!;
      const closure = this.idle.blinkClosure;
      if (closure > 0) {
        for (const [upper, lower] of [
          [19, 21],
          [20, 22],
        ] as const) {
          out[upper] = out[upper]! + closure * (1024 - out[upper]! - out[lower]!);
        }
      }
    }
    out[0] = out[1] = out[2] = 0;
    return out;
  }

  /** Each expression's intensity now (0..1), after fading: for avatars whose expressions are presets (VRM). */
  expressionWeight(expression: ExpressionName): number {
    return this.weightsNow[EXPRESSIONS.indexOf(expression)]!;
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

/** Throws a SpeechFaceError unless `values` is a Float32Array of 69 (FAP_COUNT + 1). */
export function checkFapValues(values: unknown): asserts values is FapValues {
  if (!(values instanceof Float32Array) || values.length !== FAP_COUNT + 1) {
    const what = values instanceof Float32Array ? `a Float32Array of ${values.length}` : typeof values;
    throw new SpeechFaceError(
      'INVALID_FAP_VALUES',
      `expected a Float32Array of ${FAP_COUNT + 1} FAP values, got ${what}`,
    );
  }
}

export { EXPRESSIONS };
