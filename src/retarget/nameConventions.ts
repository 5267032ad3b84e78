// Morph-target naming conventions of the avatars people already have, and their automatic detection.

import { ARKIT_BLENDSHAPES } from './arkitShapes.ts';

export const AVATAR_CONVENTIONS = ['arkit', 'vrm1', 'vrm0', 'oculus'] as const;
export type AvatarConvention = (typeof AVATAR_CONVENTIONS)[number];

/** Oculus / OpenXR visemes, the same set and order as MPEG-4 visemes 0-14 (Ready Player Me: `viseme_*`). */
export const OCULUS_VISEMES = [
  'sil',
  'PP',
  'FF',
  'TH',
  'DD',
  'kk',
  'CH',
  'SS',
  'nn',
  'RR',
  'aa',
  'E',
  'I',
  'O',
  'U',
] as const;

/** VRM 1.0 expression presets the binding drives. */
export const VRM1_PRESETS = [
  'aa',
  'ih',
  'ou',
  'ee',
  'oh',
  'blink',
  'blinkLeft',
  'blinkRight',
  'happy',
  'angry',
  'sad',
  'relaxed',
  'surprised',
  'lookUp',
  'lookDown',
  'lookLeft',
  'lookRight',
] as const;
export type Vrm1Preset = (typeof VRM1_PRESETS)[number];

/** VRM 0.x preset name of each VRM 1.0 preset (0.x has no 'surprised'). */
export const VRM0_NAMES: Readonly<Record<Vrm1Preset, string | null>> = {
  aa: 'a',
  ih: 'i',
  ou: 'u',
  ee: 'e',
  oh: 'o',
  blink: 'blink',
  blinkLeft: 'blink_l',
  blinkRight: 'blink_r',
  happy: 'joy',
  angry: 'angry',
  sad: 'sorrow',
  relaxed: 'fun',
  surprised: null,
  lookUp: 'lookup',
  lookDown: 'lookdown',
  lookLeft: 'lookleft',
  lookRight: 'lookright',
};

/** VRoid Studio's own morph names for the VRM presets, accepted as VRM 0.x names. */
const VROID_NAMES: Readonly<Partial<Record<Vrm1Preset, string>>> = {
  aa: 'Fcl_MTH_A',
  ih: 'Fcl_MTH_I',
  ou: 'Fcl_MTH_U',
  ee: 'Fcl_MTH_E',
  oh: 'Fcl_MTH_O',
  blink: 'Fcl_EYE_Close',
  blinkLeft: 'Fcl_EYE_Close_L',
  blinkRight: 'Fcl_EYE_Close_R',
  happy: 'Fcl_ALL_Joy',
  angry: 'Fcl_ALL_Angry',
  sad: 'Fcl_ALL_Sorrow',
  relaxed: 'Fcl_ALL_Fun',
  surprised: 'Fcl_ALL_Surprised',
};

/**
 * A name as compared: the part after the last '.', ':' or '|' (exporters prefix mesh names), lower case, without
 * separators; '_L' / '_R' suffixes read as 'left' / 'right' (eyeBlink_L = eyeBlinkLeft).
 */
export function normalizeMorphName(name: string): string {
  const base = name.split(/[.:|]/).pop() ?? name;
  return base
    .replace(/[_\-\s]([LR])$/u, (_, side: string) => (side === 'L' ? 'left' : 'right'))
    .toLowerCase()
    .replace(/[_\-\s]/gu, '');
}

/** The standard names of a convention, each with the spellings that count as it. */
export function conventionNames(convention: AvatarConvention): Map<string, string[]> {
  const names = new Map<string, string[]>();
  switch (convention) {
    case 'arkit':
      for (const name of ARKIT_BLENDSHAPES) names.set(name, [name]);
      break;
    case 'oculus':
      for (const name of OCULUS_VISEMES) names.set(name, [`viseme_${name}`, `v_${name}`]);
      break;
    case 'vrm1':
      for (const name of VRM1_PRESETS) names.set(name, [name]);
      break;
    case 'vrm0':
      for (const name of VRM1_PRESETS) {
        const spellings = [VRM0_NAMES[name], VROID_NAMES[name]].filter((value): value is string => Boolean(value));
        if (spellings.length > 0) names.set(name, spellings);
      }
      break;
  }
  return names;
}

/** How many of each convention's names an avatar's morph targets match; the best one, ARKit first on ties. */
export function detectConvention(morphNames: Iterable<string>): {
  convention: AvatarConvention | null;
  matches: Record<AvatarConvention, number>;
} {
  const present = new Set([...morphNames].map(normalizeMorphName));
  const matches = Object.fromEntries(AVATAR_CONVENTIONS.map((c) => [c, 0])) as Record<AvatarConvention, number>;
  for (const convention of AVATAR_CONVENTIONS) {
    for (const spellings of conventionNames(convention).values()) {
      if (spellings.some((spelling) => present.has(normalizeMorphName(spelling)))) matches[convention]++;
    }
  }
  let best: AvatarConvention | null = null;
  for (const convention of AVATAR_CONVENTIONS) {
    if (matches[convention] > 0 && (best === null || matches[convention] > matches[best])) best = convention;
  }
  return { convention: best, matches };
}
