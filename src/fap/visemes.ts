// FAP 1: the 15 MPEG-4 visemes (NOTES.md section 2), each as a preset of low-level FAPs for a face in the
// MPEG-4 neutral pose (lips touching). Hand-tuned on the default face; the Oculus / OpenXR visemes are the same
// set in the same order, and VRM's vowels are visemes 10-14.

import { addPreset, expandLipPreset, type FapPreset } from './fapPreset.ts';
import type { FapValues } from './fapFrame.ts';

export const VISEMES = [
  { id: 0, name: 'sil', phonemes: 'none' },
  { id: 1, name: 'PP', phonemes: 'p, b, m' },
  { id: 2, name: 'FF', phonemes: 'f, v' },
  { id: 3, name: 'TH', phonemes: 'T, D' },
  { id: 4, name: 'DD', phonemes: 't, d' },
  { id: 5, name: 'kk', phonemes: 'k, g' },
  { id: 6, name: 'CH', phonemes: 'tS, dZ, S' },
  { id: 7, name: 'SS', phonemes: 's, z' },
  { id: 8, name: 'nn', phonemes: 'n, l' },
  { id: 9, name: 'RR', phonemes: 'r' },
  { id: 10, name: 'aa', phonemes: 'A:' },
  { id: 11, name: 'E', phonemes: 'e' },
  { id: 12, name: 'ih', phonemes: 'I' },
  { id: 13, name: 'oh', phonemes: 'Q' },
  { id: 14, name: 'ou', phonemes: 'U' },
] as const;
export type VisemeName = (typeof VISEMES)[number]['name'];
export const VISEME_COUNT = VISEMES.length;

/**
 * Viseme presets. Lower-lip FAPs (5, 52, ...) are absolute (they include the jaw's share, NOTES.md section 7),
 * so an open vowel sets both FAP 3 and a negative FAP 5.
 */
export const VISEME_PRESETS: readonly FapPreset[] = [
  {},
  expandLipPreset({ 3: 40, 51: 120, 52: 140, 16: 80, 17: 60 }), // PP: lips pressed
  expandLipPreset({ 3: 120, 4: -160, 5: -60, 16: -280, 52: 80, 17: 60 }), // FF: lower lip under the upper teeth
  expandLipPreset({ 3: 220, 4: -140, 5: -260, 45: 380, 44: 150 }), // TH: tongue between the teeth
  expandLipPreset({ 3: 230, 4: -130, 5: -300, 44: 420, 45: 80 }), // DD: tongue tip on the ridge
  expandLipPreset({ 3: 280, 4: -110, 5: -340, 46: 420, 44: -120 }), // kk: tongue body up
  expandLipPreset({ 3: 160, 4: -220, 5: -260, 6: -110, 16: 380, 17: 380, 44: 250 }), // CH: rounded, protruded
  expandLipPreset({ 3: 90, 4: -170, 5: -210, 6: 140, 44: 200 }), // SS: teeth nearly shut, lips spread
  expandLipPreset({ 3: 230, 4: -110, 5: -290, 44: 480 }), // nn
  expandLipPreset({ 3: 190, 4: -150, 5: -260, 6: -100, 16: 220, 17: 220, 44: 200, 47: 20_000 }), // RR
  expandLipPreset({ 3: 820, 4: -220, 5: -880, 6: 60, 12: -40 }), // aa: jaw wide open
  expandLipPreset({ 3: 460, 4: -210, 5: -500, 6: 170, 12: 70 }), // E
  expandLipPreset({ 3: 300, 4: -190, 5: -330, 6: 240, 12: 90 }), // ih: spread
  expandLipPreset({ 3: 620, 4: -160, 5: -660, 6: -120, 16: 260, 17: 260 }), // oh: open and rounded
  expandLipPreset({ 3: 260, 4: -150, 5: -300, 6: -150, 16: 480, 17: 480 }), // ou: small, protruded
];

/**
 * FAP 1's blend (viseme_select1, viseme_select2, viseme_blend): `blend` in 0..63, 63 = the first viseme only,
 * as visage|SDK reads it. Adds the result to `target`.
 */
export function addVisemeBlend(target: FapValues, first: number, second: number, blend: number): FapValues {
  const weight = Math.min(63, Math.max(0, blend)) / 63;
  addPreset(target, visemePreset(first), weight);
  addPreset(target, visemePreset(second), 1 - weight);
  return target;
}

export function visemePreset(viseme: number): FapPreset {
  const preset = VISEME_PRESETS[viseme];
  if (!Number.isInteger(viseme) || !preset) {
    throw new RangeError(`viseme ${viseme} does not exist: MPEG-4 visemes are numbered 0-14 (see VISEMES)`);
  }
  return preset;
}

/** A viseme's number from its number or its name ('aa', 'PP', ...). */
export function visemeId(viseme: number | VisemeName): number {
  if (typeof viseme === 'number') return visemePreset(viseme) && viseme;
  const found = VISEMES.find((entry) => entry.name === viseme);
  if (!found)
    throw new RangeError(`unknown viseme '${String(viseme)}': use one of ${VISEMES.map((v) => v.name).join(', ')}`);
  return found.id;
}
