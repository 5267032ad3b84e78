import { FAP_COUNT, FAP_TABLE, type FapDefinition } from './fapTable.ts';

/**
 * One face pose: FAP values indexed by FAP number, `values[3]` is FAP 3 (open_jaw). Length 69; index 0 and
 * the high-level FAPs 1-2 are unused here (visemes and expressions have their own API). Units: FAP units,
 * i.e. a displacement of value × FAPU0 / 1024, or `FAP_ANGLE_UNIT_RAD` (1e-5 rad) for rotation FAPs.
 */
export type FapValues = Float32Array;

/**
 * Which FAPs a frame drives: `[69]`, indexed by FAP number, 1 = the source sets this FAP, 0 = it says nothing
 * about it (so a lower layer, e.g. a viseme, shows through). A value of 0 is a pose; only the mask means "absent".
 */
export type FapMask = Uint8Array;

/** Radians per unit of the rotation FAPs (eyeballs 23-26, head 48-50, tongue roll 47). */
export const FAP_ANGLE_UNIT_RAD = 1e-5;

/** FAP values together with the FAPs their source drives. */
export interface DrivenFaps {
  /** FAP values, see `FapValues`. */
  readonly values: FapValues;
  /** See `FapMask`. */
  readonly driven: FapMask;
}

export interface FapFrame {
  /** Seconds on the source's clock (the AudioContext clock for live and playback sources). */
  time: number;
  /** FAP values, see `FapValues`. */
  values: FapValues;
}

/** A FAP frame that says which FAPs it drives: what `SpeechFace.update` returns, for `face.applyFaps(frame)`. */
export interface DrivenFapFrame extends FapFrame, DrivenFaps {
  values: FapValues;
  driven: FapMask;
}

export function createFapValues(): FapValues {
  return new Float32Array(FAP_COUNT + 1);
}

/** A mask with no FAP driven. */
export function createFapMask(): FapMask {
  return new Uint8Array(FAP_COUNT + 1);
}

/** Marks `faps` (FAP numbers) as driven in `mask`. */
export function markDriven(mask: FapMask, faps: readonly number[]): FapMask {
  for (const fap of faps) mask[fap] = 1;
  return mask;
}

export function fapDefinition(fap: number): FapDefinition {
  const definition = FAP_TABLE[fap - 1];
  if (!definition || definition.fap !== fap) throw new RangeError(`FAP ${fap} does not exist: FAPs are numbered 1-68`);
  return definition;
}
