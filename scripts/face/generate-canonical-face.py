"""Writes src/face/canonicalFaceData.ts from the MediaPipe canonical face with iris (Apache-2.0).

The generated module holds the 478 landmark positions (cm, +x = the face's left, +y up, +z forward), the
triangles with the bridges that close the mouth and the eyes removed (NOTES.md section 5: 18 across the lips,
16 across each eye), the landmark contours the face builder needs, and the FDP -> landmark map of fdps.tsv.

Run: training/.venv/bin/python scripts/face/generate-canonical-face.py. The text is what Prettier leaves
(`fill` arrays at print width 120), so training/tests/test_generated_tables.py can regenerate it with
`canonical_face_source()` and compare it with the committed file.
"""

from __future__ import annotations

import csv
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "training" / "speechface_training" / "reference"
OUT = ROOT / "src" / "face" / "canonicalFaceData.ts"

# Landmark contours (MediaPipe face-mesh connection sets), each ordered from the face's right to its left.
CONTOURS: dict[str, list[int]] = {
    "lipsInnerUpper": [78, 191, 80, 81, 82, 13, 312, 311, 310, 415, 308],
    "lipsInnerLower": [78, 95, 88, 178, 87, 14, 317, 402, 318, 324, 308],
    "lipsOuterUpper": [61, 185, 40, 39, 37, 0, 267, 269, 270, 409, 291],
    "lipsOuterLower": [61, 146, 91, 181, 84, 17, 314, 405, 321, 375, 291],
    "rightEyeUpper": [33, 246, 161, 160, 159, 158, 157, 173, 133],
    "rightEyeLower": [33, 7, 163, 144, 145, 153, 154, 155, 133],
    "leftEyeUpper": [362, 398, 384, 385, 386, 387, 388, 466, 263],
    "leftEyeLower": [362, 382, 381, 380, 374, 373, 390, 249, 263],
    "rightBrowUpper": [70, 63, 105, 66, 107],
    "rightBrowLower": [46, 53, 52, 65, 55],
    "leftBrowUpper": [336, 296, 334, 293, 300],
    "leftBrowLower": [285, 295, 282, 283, 276],
}
# A rim of n landmarks is closed by n - 2 triangles: 20 around the mouth, 16 around each eye. (NOTES.md says 16
# per eye; the mesh has 14, and the boundary check below confirms that the eyes are then fully open.)
EXPECTED_BRIDGES = {"mouth": 18, "rightEye": 14, "leftEye": 14}
EXPECTED_BOUNDARY_LOOPS = [
    16,
    16,
    20,
    36,
]  # the eyes, the mouth, the face's outer silhouette


def read_obj(path: Path) -> tuple[list[list[float]], list[list[int]]]:
    positions: list[list[float]] = []
    triangles: list[list[int]] = []
    for line in path.read_text().splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "v":
            positions.append([float(value) for value in parts[1:4]])
        elif parts[0] == "f":
            triangles.append([int(corner.split("/")[0]) - 1 for corner in parts[1:4]])
    return positions, triangles


def remove_bridges(triangles: list[list[int]]) -> list[list[int]]:
    """Drops the triangles whose three corners all lie on one opening's rim (they close the mouth or an eye)."""
    rims = {
        "mouth": set(CONTOURS["lipsInnerUpper"] + CONTOURS["lipsInnerLower"]),
        "rightEye": set(CONTOURS["rightEyeUpper"] + CONTOURS["rightEyeLower"]),
        "leftEye": set(CONTOURS["leftEyeUpper"] + CONTOURS["leftEyeLower"]),
    }
    kept = []
    removed = dict.fromkeys(rims, 0)
    for triangle in triangles:
        rim = next((name for name, rim in rims.items() if set(triangle) <= rim), None)
        if rim is None:
            kept.append(triangle)
        else:
            removed[rim] += 1
    if removed != EXPECTED_BRIDGES:
        raise SystemExit(f"expected to remove {EXPECTED_BRIDGES} bridging triangles, removed {removed}")
    return kept


def boundary_loop_lengths(triangles: list[list[int]]) -> list[int]:
    """Lengths of the mesh's boundary loops (edges used by one triangle), sorted."""
    edge_uses: dict[tuple[int, int], int] = {}
    for triangle in triangles:
        for a, b in zip(triangle, triangle[1:] + triangle[:1], strict=True):
            key = (min(a, b), max(a, b))
            edge_uses[key] = edge_uses.get(key, 0) + 1
    neighbours: dict[int, list[int]] = {}
    for (a, b), uses in edge_uses.items():
        if uses == 1:
            neighbours.setdefault(a, []).append(b)
            neighbours.setdefault(b, []).append(a)
    lengths, seen = [], set()
    for start in neighbours:
        if start in seen:
            continue
        length, previous, current = 0, None, start
        while current not in seen:
            seen.add(current)
            length += 1
            previous, current = (
                current,
                next(n for n in neighbours[current] if n != previous),
            )
        lengths.append(length)
    return sorted(lengths)


def read_fdp_map() -> dict[str, int]:
    with (REFERENCE / "fdps.tsv").open() as handle:
        rows = csv.DictReader(handle, delimiter="\t")
        return {row["fdp"]: int(row["mediapipe_idx"]) for row in rows if row["mediapipe_idx"].strip()}


PRINT_WIDTH = 120  # .prettierrc.json


def format_numbers(values: list[float] | list[int]) -> str:
    """Numbers as Prettier fills an array of them: as many per line as fit the print width, each with its comma."""
    lines, line = [], ""
    for value in values:
        piece = (f"{value:g}" if isinstance(value, float) else str(value)) + ","
        if line and len(line) + 1 + len(piece) <= PRINT_WIDTH:
            line += " " + piece
        else:
            if line:
                lines.append(line)
            line = "  " + piece
    lines.append(line)
    return "\n".join(lines)


def canonical_face_source() -> tuple[str, str]:
    """The text of canonicalFaceData.ts and a one-line summary."""
    positions, triangles = read_obj(REFERENCE / "face_model_with_iris.obj")
    if len(positions) != 478:
        raise SystemExit(f"expected 478 vertices, found {len(positions)}")
    face_triangles = [triangle for triangle in triangles if max(triangle) < 468]  # the iris fans are redrawn
    open_triangles = remove_bridges(face_triangles)
    if boundary_loop_lengths(open_triangles) != EXPECTED_BOUNDARY_LOOPS:
        raise SystemExit(f"boundary loops {boundary_loop_lengths(open_triangles)}, expected {EXPECTED_BOUNDARY_LOOPS}")
    flat_positions = [round(value, 6) for position in positions for value in position]
    flat_triangles = [index for triangle in open_triangles for index in triangle]
    contours = "\n".join(f"  {name}: [{', '.join(map(str, indices))}]," for name, indices in CONTOURS.items())
    fdps = "\n".join(f"  '{fdp}': {index}," for fdp, index in read_fdp_map().items())
    text = f"""// Generated by scripts/face/generate-canonical-face.py from the MediaPipe canonical face with iris
// (google/mediapipe, mediapipe/modules/face_geometry/data/face_model_with_iris.obj, Apache-2.0, see NOTICE)
// and training/speechface_training/reference/fdps.tsv. Do not edit by hand.

/** Landmark count: 468 face landmarks + 10 iris landmarks (468 = right iris centre, 473 = left). */
export const CANONICAL_LANDMARK_COUNT = 478;

/** Landmark positions, [478, 3] flattened, in cm: +x = the face's left, +y up, +z forward (MPEG-4 axes). */
export const CANONICAL_POSITIONS: readonly number[] = [
{format_numbers(flat_positions)}
];

/** Face triangles, [{len(open_triangles)}, 3] flattened, counter-clockwise seen from outside, with the
 * {sum(EXPECTED_BRIDGES.values())} triangles that bridge the mouth and the eyes removed. */
export const CANONICAL_TRIANGLES: readonly number[] = [
{format_numbers(flat_triangles)}
];

/** Landmark contours, each ordered from the face's right (-x) to its left (+x). */
export const CANONICAL_CONTOURS = {{
{contours}
}} as const;
export type CanonicalContourName = keyof typeof CANONICAL_CONTOURS;

/** MPEG-4 feature point (FDP) -> landmark index, from fdps.tsv (column mediapipe_idx). */
export const FDP_LANDMARK: Readonly<Record<string, number>> = {{
{fdps}
}};
"""
    return text, f"{len(positions)} landmarks, {len(open_triangles)} triangles"


def main() -> None:
    text, summary = canonical_face_source()
    OUT.write_text(text)
    print(f"wrote {OUT.relative_to(ROOT)}: {summary}")


if __name__ == "__main__":
    main()
