// The few quantities the demo plots, derived from a FAP frame (values indexed by FAP number, FAP units).
// Lip FAPs move the lips relative to the jaw (MPEG-4), so the mouth opening is the jaw opening plus how far the
// top lip rises and the bottom lip drops: FAP3 − FAP4 − FAP5, in MNS/1024 (FAP4 > 0 lowers the top lip, FAP5 > 0
// raises the bottom lip, both close the mouth).
import type { FapValues } from '../src/index.ts';

export interface MainFap {
  /** A stable id, e.g. for the test hook. */
  readonly id: 'mouthOpening' | 'mouthWidth' | 'jaw' | 'brows';
  readonly label: string;
  /** The unit of `value`, as the plot's legend says it. */
  readonly unit: string;
  readonly color: string;
  /** The quantity from a composed FAP frame, in `unit`. */
  value(faps: FapValues): number;
}

const at = (faps: FapValues, fap: number): number => faps[fap] ?? 0;

export const MAIN_FAPS: readonly MainFap[] = [
  {
    id: 'mouthOpening',
    label: 'mouth opening (FAP 3 − 4 − 5)',
    unit: 'MNS/1024',
    color: '#e4572e',
    value: (faps) => at(faps, 3) - at(faps, 4) - at(faps, 5),
  },
  {
    id: 'mouthWidth',
    label: 'mouth width (FAP 6 + 7)',
    unit: 'MW/1024',
    color: '#2f9e44',
    value: (faps) => at(faps, 6) + at(faps, 7),
  },
  { id: 'jaw', label: 'jaw (FAP 3)', unit: 'MNS/1024', color: '#2f5bd3', value: (faps) => at(faps, 3) },
  {
    id: 'brows',
    label: 'brows (mean of FAP 31–36)',
    unit: 'ENS/1024',
    color: '#a64ac9',
    value: (faps) => (at(faps, 31) + at(faps, 32) + at(faps, 33) + at(faps, 34) + at(faps, 35) + at(faps, 36)) / 6,
  },
];

export type MainFapValues = Record<MainFap['id'], number>;

export function mainFapValues(faps: FapValues): MainFapValues {
  const values = {} as MainFapValues;
  for (const fap of MAIN_FAPS) values[fap.id] = fap.value(faps);
  return values;
}
