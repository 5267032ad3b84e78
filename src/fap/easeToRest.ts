// How a speech frame returns to rest when no model frame covers the present (between utterances, after a source
// stops): each FAP eases geometrically toward 0 with a time constant, frame-rate independently.

import type { DrivenFaps } from './fapFrame.ts';

/**
 * Eases `frame`'s FAPs `faps` (FAP numbers) toward rest by `deltaTime` seconds with time constant `restSeconds`.
 */
export function easeToRest(frame: DrivenFaps, faps: readonly number[], deltaTime: number, restSeconds: number): void {
  const keep = Math.exp(-deltaTime / restSeconds);
  const values = frame.values;
  for (const fap of faps) values[fap] = values[fap]! * keep;
}
