import { FAP_COUNT, FAP_TABLE, type FapDefinition } from './fapTable.ts';

/**
 * One face pose: FAP values indexed by FAP number, `values[3]` is FAP 3 (open_jaw). Length 69; index 0 and
 * the high-level FAPs 1-2 are unused here (visemes and expressions have their own API). Units: FAP units,
 * i.e. a displacement of value × FAPU0 / 1024, or 1e-5 rad for rotation FAPs.
 */
export type FapValues = Float32Array;

export interface FapFrame {
  /** Seconds on the source's clock (the AudioContext clock for live and playback sources). */
  time: number;
  /** FAP values, see `FapValues`. */
  values: FapValues;
}

export function createFapValues(): FapValues {
  return new Float32Array(FAP_COUNT + 1);
}

export function fapDefinition(fap: number): FapDefinition {
  const definition = FAP_TABLE[fap - 1];
  if (!definition || definition.fap !== fap) throw new RangeError(`FAP ${fap} does not exist: FAPs are numbered 1-68`);
  return definition;
}
