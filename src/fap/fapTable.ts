// The 68 MPEG-4 facial animation parameters (ISO/IEC 14496-2), from
// training/speechface_training/reference/faps.tsv (regenerate with scripts/generate-fap-table.py).
// Interfaces use FAP numbers, not names: implementations disagree on some names.

/** The unit a FAP is measured in: a FAPU (face-size unit, value × FAPU0 / 1024) or AU (1e-5 rad). */
export const FAPU_NAMES = ['IRISD', 'ES', 'ENS', 'MNS', 'MW', 'AU', 'na'] as const;
export type FapuName = (typeof FAPU_NAMES)[number];

export interface FapDefinition {
  /** FAP number, 1-68. */
  readonly fap: number;
  readonly name: string;
  readonly fapu: FapuName;
  /** 'U' unidirectional (only >= 0 is meaningful), 'B' bidirectional. */
  readonly direction: 'U' | 'B' | 'na';
  /** What a positive value does, in the face's own frame (+x = the face's left, +y up, +z forward). */
  readonly positiveMotion: string;
  readonly group: number;
  /** The MPEG-4 feature point it moves, e.g. '2.1'; 'na' where none. */
  readonly fdp: string;
}

export const FAP_TABLE: readonly FapDefinition[] = [
  { fap: 1, name: 'viseme', fapu: 'na', direction: 'na', positiveMotion: 'na', group: 1, fdp: 'na' },
  { fap: 2, name: 'expression', fapu: 'na', direction: 'na', positiveMotion: 'na', group: 1, fdp: 'na' },
  { fap: 3, name: 'open_jaw', fapu: 'MNS', direction: 'U', positiveMotion: 'down(-y)', group: 2, fdp: '2.1' },
  { fap: 4, name: 'lower_t_midlip', fapu: 'MNS', direction: 'B', positiveMotion: 'down(-y)', group: 2, fdp: '2.2' },
  { fap: 5, name: 'raise_b_midlip', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 2, fdp: '2.3' },
  { fap: 6, name: 'stretch_l_cornerlip', fapu: 'MW', direction: 'B', positiveMotion: 'left(+x)', group: 2, fdp: '2.4' },
  {
    fap: 7,
    name: 'stretch_r_cornerlip',
    fapu: 'MW',
    direction: 'B',
    positiveMotion: 'right(-x)',
    group: 2,
    fdp: '2.5',
  },
  { fap: 8, name: 'lower_t_lip_lm', fapu: 'MNS', direction: 'B', positiveMotion: 'down(-y)', group: 2, fdp: '2.6' },
  { fap: 9, name: 'lower_t_lip_rm', fapu: 'MNS', direction: 'B', positiveMotion: 'down(-y)', group: 2, fdp: '2.7' },
  { fap: 10, name: 'raise_b_lip_lm', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 2, fdp: '2.8' },
  { fap: 11, name: 'raise_b_lip_rm', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 2, fdp: '2.9' },
  { fap: 12, name: 'raise_l_cornerlip', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 2, fdp: '2.4' },
  { fap: 13, name: 'raise_r_cornerlip', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 2, fdp: '2.5' },
  { fap: 14, name: 'thrust_jaw', fapu: 'MNS', direction: 'U', positiveMotion: 'forward(+z)', group: 2, fdp: '2.1' },
  { fap: 15, name: 'shift_jaw', fapu: 'MW', direction: 'B', positiveMotion: 'right(-x)', group: 2, fdp: '2.1' },
  { fap: 16, name: 'push_b_lip', fapu: 'MNS', direction: 'B', positiveMotion: 'forward(+z)', group: 2, fdp: '2.3' },
  { fap: 17, name: 'push_t_lip', fapu: 'MNS', direction: 'B', positiveMotion: 'forward(+z)', group: 2, fdp: '2.2' },
  { fap: 18, name: 'depress_chin', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 2, fdp: '2.10' },
  {
    fap: 19,
    name: 'close_t_l_eyelid',
    fapu: 'IRISD',
    direction: 'B',
    positiveMotion: 'down(-y)',
    group: 3,
    fdp: '3.1',
  },
  {
    fap: 20,
    name: 'close_t_r_eyelid',
    fapu: 'IRISD',
    direction: 'B',
    positiveMotion: 'down(-y)',
    group: 3,
    fdp: '3.2',
  },
  { fap: 21, name: 'close_b_l_eyelid', fapu: 'IRISD', direction: 'B', positiveMotion: 'up(+y)', group: 3, fdp: '3.3' },
  { fap: 22, name: 'close_b_r_eyelid', fapu: 'IRISD', direction: 'B', positiveMotion: 'up(+y)', group: 3, fdp: '3.4' },
  { fap: 23, name: 'yaw_l_eyeball', fapu: 'AU', direction: 'B', positiveMotion: 'left', group: 3, fdp: 'na' },
  { fap: 24, name: 'yaw_r_eyeball', fapu: 'AU', direction: 'B', positiveMotion: 'left', group: 3, fdp: 'na' },
  { fap: 25, name: 'pitch_l_eyeball', fapu: 'AU', direction: 'B', positiveMotion: 'down', group: 3, fdp: 'na' },
  { fap: 26, name: 'pitch_r_eyeball', fapu: 'AU', direction: 'B', positiveMotion: 'down', group: 3, fdp: 'na' },
  { fap: 27, name: 'thrust_l_eyeball', fapu: 'ES', direction: 'B', positiveMotion: 'forward(+z)', group: 3, fdp: 'na' },
  { fap: 28, name: 'thrust_r_eyeball', fapu: 'ES', direction: 'B', positiveMotion: 'forward(+z)', group: 3, fdp: 'na' },
  { fap: 29, name: 'dilate_l_pupil', fapu: 'IRISD', direction: 'B', positiveMotion: 'growing', group: 3, fdp: '3.5' },
  { fap: 30, name: 'dilate_r_pupil', fapu: 'IRISD', direction: 'B', positiveMotion: 'growing', group: 3, fdp: '3.6' },
  { fap: 31, name: 'raise_l_i_eyebrow', fapu: 'ENS', direction: 'B', positiveMotion: 'up(+y)', group: 4, fdp: '4.1' },
  { fap: 32, name: 'raise_r_i_eyebrow', fapu: 'ENS', direction: 'B', positiveMotion: 'up(+y)', group: 4, fdp: '4.2' },
  { fap: 33, name: 'raise_l_m_eyebrow', fapu: 'ENS', direction: 'B', positiveMotion: 'up(+y)', group: 4, fdp: '4.3' },
  { fap: 34, name: 'raise_r_m_eyebrow', fapu: 'ENS', direction: 'B', positiveMotion: 'up(+y)', group: 4, fdp: '4.4' },
  { fap: 35, name: 'raise_l_o_eyebrow', fapu: 'ENS', direction: 'B', positiveMotion: 'up(+y)', group: 4, fdp: '4.5' },
  { fap: 36, name: 'raise_r_o_eyebrow', fapu: 'ENS', direction: 'B', positiveMotion: 'up(+y)', group: 4, fdp: '4.6' },
  { fap: 37, name: 'squeeze_l_eyebrow', fapu: 'ES', direction: 'B', positiveMotion: 'right(-x)', group: 4, fdp: '4.1' },
  { fap: 38, name: 'squeeze_r_eyebrow', fapu: 'ES', direction: 'B', positiveMotion: 'left(+x)', group: 4, fdp: '4.2' },
  { fap: 39, name: 'puff_l_cheek', fapu: 'ES', direction: 'B', positiveMotion: 'left(+x)', group: 5, fdp: '5.1' },
  { fap: 40, name: 'puff_r_cheek', fapu: 'ES', direction: 'B', positiveMotion: 'right(-x)', group: 5, fdp: '5.2' },
  { fap: 41, name: 'lift_l_cheek', fapu: 'ENS', direction: 'U', positiveMotion: 'up(+y)', group: 5, fdp: '5.3' },
  { fap: 42, name: 'lift_r_cheek', fapu: 'ENS', direction: 'U', positiveMotion: 'up(+y)', group: 5, fdp: '5.4' },
  { fap: 43, name: 'shift_tongue_tip', fapu: 'MW', direction: 'B', positiveMotion: 'right(-x)', group: 6, fdp: '6.1' },
  { fap: 44, name: 'raise_tongue_tip', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 6, fdp: '6.1' },
  {
    fap: 45,
    name: 'thrust_tongue_tip',
    fapu: 'MW',
    direction: 'B',
    positiveMotion: 'forward(+z)',
    group: 6,
    fdp: '6.1',
  },
  { fap: 46, name: 'raise_tongue', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 6, fdp: '6.2' },
  {
    fap: 47,
    name: 'tongue_roll',
    fapu: 'AU',
    direction: 'U',
    positiveMotion: 'concave upward',
    group: 6,
    fdp: '6.3,6.4',
  },
  { fap: 48, name: 'head_pitch', fapu: 'AU', direction: 'B', positiveMotion: 'down', group: 7, fdp: '7.1' },
  { fap: 49, name: 'head_yaw', fapu: 'AU', direction: 'B', positiveMotion: 'left', group: 7, fdp: '7.1' },
  { fap: 50, name: 'head_roll', fapu: 'AU', direction: 'B', positiveMotion: 'right', group: 7, fdp: '7.1' },
  { fap: 51, name: 'lower_t_midlip_o', fapu: 'MNS', direction: 'B', positiveMotion: 'down(-y)', group: 8, fdp: '8.1' },
  { fap: 52, name: 'raise_b_midlip_o', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 8, fdp: '8.2' },
  {
    fap: 53,
    name: 'stretch_l_cornerlip_o',
    fapu: 'MW',
    direction: 'B',
    positiveMotion: 'left(+x)',
    group: 8,
    fdp: '8.3',
  },
  {
    fap: 54,
    name: 'stretch_r_cornerlip_o',
    fapu: 'MW',
    direction: 'B',
    positiveMotion: 'right(-x)',
    group: 8,
    fdp: '8.4',
  },
  { fap: 55, name: 'lower_t_lip_lm_o', fapu: 'MNS', direction: 'B', positiveMotion: 'down(-y)', group: 8, fdp: '8.5' },
  { fap: 56, name: 'lower_t_lip_rm_o', fapu: 'MNS', direction: 'B', positiveMotion: 'down(-y)', group: 8, fdp: '8.6' },
  { fap: 57, name: 'raise_b_lip_lm_o', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 8, fdp: '8.7' },
  { fap: 58, name: 'raise_b_lip_rm_o', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 8, fdp: '8.8' },
  { fap: 59, name: 'raise_l_cornerlip_o', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 8, fdp: '8.3' },
  { fap: 60, name: 'raise_r_cornerlip_o', fapu: 'MNS', direction: 'B', positiveMotion: 'up(+y)', group: 8, fdp: '8.4' },
  { fap: 61, name: 'stretch_l_nose', fapu: 'ENS', direction: 'B', positiveMotion: 'left(+x)', group: 9, fdp: '9.1' },
  { fap: 62, name: 'stretch_r_nose', fapu: 'ENS', direction: 'B', positiveMotion: 'right(-x)', group: 9, fdp: '9.2' },
  { fap: 63, name: 'raise_nose', fapu: 'ENS', direction: 'B', positiveMotion: 'up(+y)', group: 9, fdp: '9.3' },
  { fap: 64, name: 'bend_nose', fapu: 'ENS', direction: 'B', positiveMotion: 'right(-x)', group: 9, fdp: '9.3' },
  { fap: 65, name: 'raise_l_ear', fapu: 'ENS', direction: 'B', positiveMotion: 'up(+y)', group: 10, fdp: '10.1' },
  { fap: 66, name: 'raise_r_ear', fapu: 'ENS', direction: 'B', positiveMotion: 'up(+y)', group: 10, fdp: '10.2' },
  { fap: 67, name: 'pull_l_ear', fapu: 'ENS', direction: 'B', positiveMotion: 'left(+x)', group: 10, fdp: '10.3' },
  { fap: 68, name: 'pull_r_ear', fapu: 'ENS', direction: 'B', positiveMotion: 'right(-x)', group: 10, fdp: '10.4' },
];

/** The number of FAPs; a FAP frame is indexed by FAP number (index 0 unused). */
export const FAP_COUNT = 68;
