"""Writes src/fap/fapTable.ts from training/speechface_training/reference/faps.tsv, formatted as Prettier leaves it.

Run: python3 scripts/generate-fap-table.py (from anywhere). training/tests/test_generated_tables.py regenerates
the text with `fap_table_source()` and compares it with the committed file, so the two cannot drift apart.
"""

import csv
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "training" / "speechface_training" / "reference" / "faps.tsv"
OUT = ROOT / "src" / "fap" / "fapTable.ts"
PRINT_WIDTH = 120  # .prettierrc.json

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


def _entry(row: dict[str, str]) -> str:
    """One FAP as an object literal: on one line when it fits the print width, else one property per line."""
    fields = [
        f"fap: {row['fap']}",
        f"name: '{row['name']}'",
        f"fapu: '{row['fapu']}'",
        f"direction: '{row['direction']}'",
        f"positiveMotion: '{row['positive_motion']}'",
        f"group: {row['group']}",
        f"fdp: '{row['fdp']}'",
    ]
    line = "  { " + ", ".join(fields) + " },"
    if len(line) <= PRINT_WIDTH:
        return line
    return "\n".join(["  {", *(f"    {field}," for field in fields), "  },"])


def fap_table_source(source: Path = SOURCE) -> str:
    with source.open(encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle, delimiter="\t"))
    lines = [HEADER, "export const FAP_TABLE: readonly FapDefinition[] = ["]
    lines += [_entry(row) for row in rows]
    lines += ["];", "", "/** The number of FAPs; a FAP frame is indexed by FAP number (index 0 unused). */"]
    lines += [f"export const FAP_COUNT = {len(rows)};", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    OUT.write_text(fap_table_source(), encoding="utf-8")
    print(f"wrote {OUT.relative_to(ROOT)}")
