// The frame `SpeechFace.update` hands to a face: the model's FAPs where a model frame covers the present, else
// easing toward rest, frame-rate independently, with a mask that says which FAPs the speech drives.

import { createFapMask, createFapValues, markDriven, type DrivenFapFrame } from './fapFrame.ts';

/**
 * Below this magnitude (FAP units) a FAP easing to rest is at rest: 0.5 / 1024 FAPU0, under 0.02 mm of lip on
 * the default face (or 5e-6 rad). Geometric decay in float32 never reaches 0 (it ends on a subnormal), so it
 * stops here, at exactly 0 and undriven.
 */
export const REST_FAP_UNITS = 0.5;

export class SpeechOutputFrame {
  /** Reused by every call; `values` and `driven` are `[69]`, indexed by FAP number. */
  readonly frame: DrivenFapFrame = { time: 0, values: createFapValues(), driven: createFapMask() };

  /**
   * @param faps the FAP numbers the model drives (its sidecar's `output.faps`)
   * @param restSeconds time constant, s, of the ease to rest
   */
  constructor(
    private readonly faps: readonly number[],
    private readonly restSeconds: number,
  ) {}

  /** A model frame was just sampled into `frame.values`: the model's FAPs drive. */
  markModelDriven(): void {
    markDriven(this.frame.driven, this.faps);
  }

  /**
   * No model frame covers the present: the model's FAPs ease toward rest by `deltaTime` seconds; one that reaches
   * rest (`REST_FAP_UNITS`) becomes exactly 0 and undriven, so a viseme or expression under it shows in full.
   */
  easeToRest(deltaTime: number): void {
    const keep = Math.exp(-deltaTime / this.restSeconds);
    const { values, driven } = this.frame;
    for (const fap of this.faps) {
      const value = values[fap]! * keep;
      const atRest = Math.abs(value) < REST_FAP_UNITS;
      values[fap] = atRest ? 0 : value;
      if (atRest) driven[fap] = 0;
    }
  }

  /** At rest at once, nothing driven (a source was disconnected). */
  reset(): void {
    this.frame.values.fill(0);
    this.frame.driven.fill(0);
  }
}
