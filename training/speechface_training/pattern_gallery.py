"""Face patterns drawn as 2-D faces (the paper's Fig. 4), with matplotlib.

Each pattern's centroid moves the MPEG-4 feature points of the canonical face (reference/face_model_with_iris.obj,
FDP -> landmark from fdps.tsv) by FAP x FAPU0 / 1024 along the FAP's positive-motion direction (faps.tsv), the
same conversion `prepare` inverts (`video.landmarks_to_faps`); the FAPU0 are measured on the canonical face. The
contours joining the points (lips, eyes, brows, nose, chin) are drawn front-on (x, y). Drawing-only choice: the
chin corners 2.11/2.12 follow half of the chin's (2.1) displacement, so that the jaw line bends instead of
kinking; FAPs along z (protrusion) and rotations do not show.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from speechface_training.video.head_pose import canonical_face_cm
from speechface_training.video.landmarks_to_faps import translation_fap_table
from speechface_training.video.neutral import measure_fapu_cm

# Contours as FDP names, drawn in order; closed ones end where they start.
CONTOURS: dict[str, tuple[tuple[str, ...], bool]] = {
    "outer_lips": (("8.4", "8.6", "8.1", "8.5", "8.3", "8.7", "8.2", "8.8"), True),
    "inner_lips": (("2.5", "2.7", "2.2", "2.6", "2.4", "2.8", "2.3", "2.9"), True),
    "left_eye": (("3.11", "3.1", "3.7", "3.3"), True),
    "right_eye": (("3.8", "3.2", "3.12", "3.4"), True),
    "left_brow": (("4.1", "4.3", "4.5"), False),
    "right_brow": (("4.2", "4.4", "4.6"), False),
    "nose": (("9.1", "9.3", "9.2"), False),
    "jaw": (("2.13", "2.11", "2.1", "2.12", "2.14"), False),
}
CHIN_FOLLOWERS: tuple[str, ...] = ("2.11", "2.12")  # move with half the chin's displacement


@lru_cache(maxsize=1)
def _landmark_of_fdp() -> dict[str, int]:
    text = resources.files("speechface_training").joinpath("reference", "fdps.tsv").read_text(encoding="utf-8")
    return {
        row["fdp"]: int(row["mediapipe_idx"])
        for row in csv.DictReader(text.splitlines(), delimiter="\t")
        if row["mediapipe_idx"].strip().isdigit()
    }


def displaced_face(fap_ids: Sequence[int], values: np.ndarray) -> np.ndarray:
    """The canonical face (478, 3) in cm with the translation FAPs of `values` (len(fap_ids),) applied."""
    face = canonical_face_cm().copy()
    fapu_cm = measure_fapu_cm(face)
    table = translation_fap_table()
    for fap, value in zip(fap_ids, np.asarray(values, dtype=np.float64), strict=True):
        if int(fap) not in table:
            continue  # rotations and FAPs without a landmark are not drawn
        landmark, fapu_name, direction = table[int(fap)]
        face[landmark] += value * fapu_cm[fapu_name] / 1024.0 * direction
    chin = _landmark_of_fdp()["2.1"]
    chin_shift = face[chin] - canonical_face_cm()[chin]
    for name in CHIN_FOLLOWERS:
        face[_landmark_of_fdp()[name]] += 0.5 * chin_shift
    return face


def contour_points(face: np.ndarray) -> dict[str, np.ndarray]:
    """(points, 2) x/y polyline of each contour of a (478, 3) face, closed ones repeating their first point."""
    fdp = _landmark_of_fdp()
    lines = {}
    for name, (points, closed) in CONTOURS.items():
        indices = [fdp[point] for point in points] + ([fdp[points[0]]] if closed else [])
        lines[name] = face[indices, :2]
    return lines


def draw_gallery(
    path: str | Path,
    fap_ids: Sequence[int],
    centroids: np.ndarray,
    counts: Sequence[int],
    *,
    title: str,
    columns: int = 6,
    exaggeration: float = 2.0,
) -> None:
    """Write a PNG grid of the patterns (P, F) drawn as faces, each titled with its index and frame count.

    Displacements are multiplied by `exaggeration` (say so in `title`): speech moves the lips by millimetres,
    which at true scale hardly shows on a whole face.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    centroids = np.asarray(centroids, dtype=np.float64)
    rows = int(np.ceil(len(centroids) / columns))
    figure, axes = plt.subplots(rows, columns, figsize=(columns * 1.9, rows * 2.1), squeeze=False)
    neutral_lines = contour_points(canonical_face_cm())
    for index, axis in enumerate(axes.flat):
        axis.set_axis_off()
        if index >= len(centroids):
            continue
        for line in neutral_lines.values():
            axis.plot(line[:, 0], line[:, 1], color="0.85", linewidth=0.8)
        for name, line in contour_points(displaced_face(fap_ids, exaggeration * centroids[index])).items():
            colour = "tab:red" if "lips" in name else "black"
            axis.plot(line[:, 0], line[:, 1], color=colour, linewidth=1.2)
        axis.set_aspect("equal")
        axis.set_xlim(-6.5, 6.5)
        axis.set_ylim(-9.5, 5.5)
        axis.set_title(f"{index}  (n={counts[index]})", fontsize=8)
    figure.suptitle(title, fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
