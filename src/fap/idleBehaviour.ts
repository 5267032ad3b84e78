// Idle life: blinks at natural intervals, gaze saccades, and slow small head motion. Deterministic for a given
// seed and sequence of time steps, frame-rate independent (the state advances in seconds, not frames).

import { SpeechFaceError } from '../errors.ts';
import { createFapValues, type FapValues } from './fapFrame.ts';

export interface IdleOptions {
  /** Blink at natural intervals (default true). */
  blinks?: boolean;
  /** Small gaze jumps (default true). */
  saccades?: boolean;
  /** Slow head drift (default true). */
  headMotion?: boolean;
  /** Seed of the pseudo-random timing (default 1). */
  seed?: number;
  /** Mean time between blinks, s (default 3.5; people blink every 2-10 s at rest). */
  meanBlinkIntervalSeconds?: number;
}

/** Blink timing, s: the lid closes fast and opens slower (about 0.3 s in all). */
const BLINK_CLOSE_S = 0.08;
const BLINK_HOLD_S = 0.03;
const BLINK_OPEN_S = 0.17;
/** Share of blinks followed by a second one 0.3-0.4 s later. */
const DOUBLE_BLINK_SHARE = 0.12;
/** Saccade target spread, 1e-5 rad: about ±5° across, ±3° up and down. */
const SACCADE_YAW = 9_000;
const SACCADE_PITCH = 5_000;
/** Eye movement time constant, s: a saccade lands in about 60 ms. */
const SACCADE_TIME_CONSTANT_S = 0.02;
/** The upper lid follows the eye's pitch (FAP 19 per unit of FAP 25): about 0.65 IRISD per 0.4 rad. */
const LID_FOLLOWS_PITCH = 0.0065;
/** Head drift amplitudes, 1e-5 rad, and frequencies, Hz. */
const HEAD_AMPLITUDE = { pitch: 1_800, yaw: 2_600, roll: 1_100 } as const;

/** mulberry32: a small seeded PRNG, uniform in [0, 1). */
function random(seed: number): () => number {
  let state = seed >>> 0;
  return () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

export class IdleBehaviour {
  /** Idle FAPs: eyeballs (23-26), upper lids following the gaze (19, 20), head (48-50). */
  readonly values: FapValues = createFapValues();
  /** How closed a blink has the lids now: 0 open .. 1 shut. */
  blinkClosure = 0;
  /** The FAPs this idle life moves with its options: lids (blinks, gaze), eyeballs (saccades), head. */
  readonly drivenFaps: readonly number[];

  private readonly next: () => number;
  private readonly options: Required<IdleOptions>;
  private time = 0;
  private nextBlinkAt: number;
  private blinkStartedAt = -Infinity;
  private nextSaccadeAt: number;
  /** [yaw, pitch], 1e-5 rad: where the eyes are heading and where they are (updated in place, every frame). */
  private readonly gazeTarget = [0, 0];
  private readonly gaze = [0, 0];
  private readonly headPhases: number[];
  private readonly headFrequencies: number[];

  constructor(options: IdleOptions = {}) {
    this.options = validateIdleOptions(options);
    this.next = random(this.options.seed);
    this.nextBlinkAt = 0.8 + this.next() * 2;
    this.nextSaccadeAt = 0.5 + this.next();
    this.headPhases = Array.from({ length: 6 }, () => this.next() * Math.PI * 2);
    this.headFrequencies = Array.from({ length: 6 }, (_, i) => (i % 2 === 0 ? 0.07 : 0.19) + this.next() * 0.08);
    const { blinks, saccades, headMotion } = this.options;
    this.drivenFaps = [
      ...(blinks || saccades ? [19, 20] : []),
      ...(saccades ? [23, 24, 25, 26] : []),
      ...(headMotion ? [48, 49, 50] : []),
    ];
  }

  /** Advances by `deltaTime` seconds and refreshes `values` and `blinkClosure`. */
  update(deltaTime: number): void {
    if (!Number.isFinite(deltaTime) || deltaTime < 0) {
      throw new SpeechFaceError(
        'INVALID_FACE_OPTIONS',
        `deltaTime must be a finite number of seconds >= 0, got ${deltaTime}`,
      );
    }
    this.time += deltaTime;
    this.updateBlink();
    this.updateGaze(deltaTime);
    this.updateHead();
  }

  private updateBlink(): void {
    if (!this.options.blinks) {
      this.blinkClosure = 0;
      return;
    }
    if (this.time >= this.nextBlinkAt) {
      this.blinkStartedAt = this.nextBlinkAt;
      const double = this.next() < DOUBLE_BLINK_SHARE;
      const interval = double
        ? 0.3 + this.next() * 0.1
        : Math.min(10, 1.2 - Math.log(1 - this.next()) * (this.options.meanBlinkIntervalSeconds - 1.2));
      this.nextBlinkAt += Math.max(interval, BLINK_CLOSE_S + BLINK_HOLD_S + BLINK_OPEN_S);
    }
    const t = this.time - this.blinkStartedAt;
    if (t < BLINK_CLOSE_S) this.blinkClosure = ease(t / BLINK_CLOSE_S);
    else if (t < BLINK_CLOSE_S + BLINK_HOLD_S) this.blinkClosure = 1;
    else if (t < BLINK_CLOSE_S + BLINK_HOLD_S + BLINK_OPEN_S) {
      this.blinkClosure = 1 - ease((t - BLINK_CLOSE_S - BLINK_HOLD_S) / BLINK_OPEN_S);
    } else this.blinkClosure = 0;
  }

  private updateGaze(deltaTime: number): void {
    if (!this.options.saccades) {
      this.gaze[0] = this.gaze[1] = 0;
    } else {
      if (this.time >= this.nextSaccadeAt) {
        // Mostly small jumps around the centre, now and then back to it.
        const back = this.next() < 0.3;
        this.gazeTarget[0] = back ? 0 : (this.next() * 2 - 1) * SACCADE_YAW;
        this.gazeTarget[1] = back ? 0 : (this.next() * 2 - 1) * SACCADE_PITCH;
        this.nextSaccadeAt = this.time + 0.6 - Math.log(1 - this.next()) * 1.2;
      }
      const keep = Math.exp(-deltaTime / SACCADE_TIME_CONSTANT_S);
      for (let i = 0; i < 2; i++) this.gaze[i] = this.gazeTarget[i]! + (this.gaze[i]! - this.gazeTarget[i]!) * keep;
    }
    const yaw = this.gaze[0]!;
    const pitch = this.gaze[1]!;
    this.values[23] = yaw;
    this.values[24] = yaw;
    this.values[25] = pitch;
    this.values[26] = pitch;
    this.values[19] = pitch * LID_FOLLOWS_PITCH;
    this.values[20] = pitch * LID_FOLLOWS_PITCH;
  }

  private updateHead(): void {
    if (!this.options.headMotion) {
      this.values[48] = this.values[49] = this.values[50] = 0;
      return;
    }
    this.values[48] = HEAD_AMPLITUDE.pitch * this.headWave(0);
    this.values[49] = HEAD_AMPLITUDE.yaw * this.headWave(1);
    this.values[50] = HEAD_AMPLITUDE.roll * this.headWave(2);
  }

  /** Head drift about `axis` (0 pitch, 1 yaw, 2 roll) now: two sines, -1..1. */
  private headWave(axis: number): number {
    const a = this.headPhases[2 * axis]! + 2 * Math.PI * this.headFrequencies[2 * axis]! * this.time;
    const b = this.headPhases[2 * axis + 1]! + 2 * Math.PI * this.headFrequencies[2 * axis + 1]! * this.time;
    return 0.7 * Math.sin(a) + 0.3 * Math.sin(b);
  }
}

function ease(t: number): number {
  return 0.5 - 0.5 * Math.cos(Math.PI * Math.min(1, Math.max(0, t)));
}

export function validateIdleOptions(options: IdleOptions): Required<IdleOptions> {
  if (typeof options !== 'object' || options === null) {
    throw new SpeechFaceError('INVALID_FACE_OPTIONS', `idle must be true, false or an object, got ${String(options)}`);
  }
  for (const key of ['blinks', 'saccades', 'headMotion'] as const) {
    if (options[key] !== undefined && typeof options[key] !== 'boolean') {
      throw new SpeechFaceError('INVALID_FACE_OPTIONS', `idle.${key} must be a boolean, got ${String(options[key])}`);
    }
  }
  const seed = options.seed ?? 1;
  if (!Number.isInteger(seed))
    throw new SpeechFaceError('INVALID_FACE_OPTIONS', `idle.seed must be an integer, got ${seed}`);
  const mean = options.meanBlinkIntervalSeconds ?? 3.5;
  if (!Number.isFinite(mean) || mean < 1.5 || mean > 30) {
    throw new SpeechFaceError('INVALID_FACE_OPTIONS', `idle.meanBlinkIntervalSeconds must be 1.5-30 s, got ${mean}`);
  }
  return {
    blinks: options.blinks ?? true,
    saccades: options.saccades ?? true,
    headMotion: options.headMotion ?? true,
    seed,
    meanBlinkIntervalSeconds: mean,
  };
}
