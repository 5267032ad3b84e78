// A composed FAP frame → VRM 1.0 expression preset weights (aa ih ou ee oh, blink / blinkLeft / blinkRight, happy
// angry sad surprised, and the gaze in degrees), written once for both VRM paths: morph targets named as presets
// (AvatarTarget) and a three-vrm VRM's expression manager and look-at (VrmTarget).

import type { ComposedFaps } from '../fap/faceDriver.ts';
import { FAP_ANGLE_UNIT_RAD } from '../fap/fapFrame.ts';
import { FapToVisemes } from './fapToVisemes.ts';
import type { Vrm1Preset } from './nameConventions.ts';

/** VRM's five vowels, in the order of `VRM_VOWEL_VISEMES`. */
export const VRM_VOWELS = ['aa', 'ee', 'ih', 'oh', 'ou'] as const;
/** MPEG-4 visemes 10-14, the vowels VRM's five stand for, in `VRM_VOWELS`' order. */
const VRM_VOWEL_VISEMES = [10, 11, 12, 13, 14];
/** Lid closure (IRISD units): upper (+ = down) + lower (+ = up) = 1024 shuts the eye. */
const SHUT_LIDS = 1024;
const DEGREES_PER_RADIAN = 180 / Math.PI;

function clamp01(value: number): number {
  return Math.min(1, Math.max(0, value));
}

/** Where the weights go: a morph-target write or `expressionManager.setValue`. */
export type VrmPresetSink = (preset: Vrm1Preset, weight: number) => void;

export class VrmPresetSolver {
  private readonly vowels = new FapToVisemes(VRM_VOWEL_VISEMES);

  /**
   * @param sideBlinks true when the avatar has both `blinkLeft` and `blinkRight` (each lid on its own side);
   *   otherwise one `blink` closes as far as the more open eye.
   */
  constructor(private readonly sideBlinks: boolean) {}

  /** Sets the mouth, lid and emotion presets of `frame` (each 0..1) through `sink`. */
  solve(frame: ComposedFaps, sink: VrmPresetSink): void {
    const f = frame.values;
    const vowels = this.vowels.solve(frame.speech);
    for (let i = 0; i < VRM_VOWELS.length; i++) sink(VRM_VOWELS[i]!, vowels[i]!);
    // Lid closure (FAP 19 + 21 = 1024 is shut) on the avatar's own left and right.
    const left = clamp01((f[19]! + f[21]!) / SHUT_LIDS);
    const right = clamp01((f[20]! + f[22]!) / SHUT_LIDS);
    if (this.sideBlinks) {
      sink('blinkLeft', left);
      sink('blinkRight', right);
    } else sink('blink', Math.min(left, right));
    const fear = frame.expressionWeight('fear');
    sink('happy', frame.expressionWeight('joy'));
    sink('angry', clamp01(frame.expressionWeight('anger') + 0.5 * frame.expressionWeight('disgust')));
    sink('sad', clamp01(frame.expressionWeight('sadness') + 0.3 * fear));
    sink('surprised', clamp01(frame.expressionWeight('surprise') + 0.6 * fear));
  }
}

/**
 * The gaze of a frame as VRM look-at angles in degrees: `yaw` + = towards the avatar's own left, `pitch` + = down
 * (three-vrm's `VRMLookAt` convention), each the mean of the two eyes (FAPs 23/24 yaw, 25/26 pitch, 1e-5 rad).
 */
export function vrmGazeDegrees(values: ComposedFaps['values'], out: { yaw: number; pitch: number }): void {
  out.yaw = ((values[23]! + values[24]!) / 2) * FAP_ANGLE_UNIT_RAD * DEGREES_PER_RADIAN;
  out.pitch = ((values[25]! + values[26]!) / 2) * FAP_ANGLE_UNIT_RAD * DEGREES_PER_RADIAN;
}
