"""Writes src/fap/fapTable.ts from training/speechface_training/reference/faps.tsv (run from the repo root)."""

import csv
from pathlib import Path

HEADER = """// The 68 MPEG-4 facial animation parameters (ISO/IEC 14496-2), from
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
"""

rows = list(csv.DictReader(Path("training/speechface_training/reference/faps.tsv").open(), delimiter="\t"))
lines = [HEADER, "export const FAP_TABLE: readonly FapDefinition[] = ["]
for r in rows:
    lines.append(
        f"  {{ fap: {r['fap']}, name: '{r['name']}', fapu: '{r['fapu']}', direction: '{r['direction']}', "
        f"positiveMotion: '{r['positive_motion']}', group: {r['group']}, fdp: '{r['fdp']}' }},"
    )
lines += ["];", "", "/** The number of FAPs; a FAP frame is indexed by FAP number (index 0 unused). */",
          "export const FAP_COUNT = 68;", ""]
Path("src/fap/fapTable.ts").write_text("\n".join(lines))
