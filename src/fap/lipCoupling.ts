// Lip coupling: MPEG-4 moves the inner lip contour (FAPs 4-13) and the outer one (FAPs 51-60) with separate FAPs,
// and a source that drives only one contour would tear the lip. As Xface does, an outer-lip FAP the source does
// not drive takes its inner partner's value.

import type { FapMask, FapValues } from './fapFrame.ts';

/** FAP n (4-13, inner lip contour) and FAP n + 47 (51-60, outer lip contour) move the same point of the lip. */
export const OUTER_LIP_FAP_OFFSET = 47;
/** The inner-lip FAPs that have an outer-lip partner. */
export const FIRST_INNER_LIP_FAP = 4;
export const LAST_INNER_LIP_FAP = 13;

/**
 * Where `source` drives an inner-lip FAP but not its outer partner, copies the inner value onto the outer FAP
 * of `values` and marks it in `driven`, in place.
 */
export function coupleOuterLips(values: FapValues, source: Readonly<FapMask>, driven: FapMask): void {
  for (let inner = FIRST_INNER_LIP_FAP; inner <= LAST_INNER_LIP_FAP; inner++) {
    const outer = inner + OUTER_LIP_FAP_OFFSET;
    if (source[outer] || !source[inner]) continue;
    values[outer] = values[inner]!;
    driven[outer] = 1;
  }
}
