"""Pose-removed landmarks → MPEG-4 FAPs, with the conventions of reference/NOTES.md §7 and faps.tsv / fdps.tsv.

Translation FAPs: FAP_k(t) = 1024 · ((p(t) − p_neutral) · u_k) / FAPU0_k, where p is the landmark of FAP k's
FDP (fdps.tsv `mediapipe_idx`), u_k its positive-motion unit vector (faps.tsv: left = +x, up = +y, forward = +z,
all in the face's own frame) and FAPU0_k its unit in cm. Lip FAPs are displacements of the lip points themselves:
jaw motion is not subtracted (MPEG-4's open_jaw "does not affect mouth opening"). Unidirectional FAPs (3, 14, 41,
42) are clamped at 0, since the standard gives them no negative values.

Rotation FAPs, in 1e-5 rad: head pitch/yaw/roll 48–50 from the pose fit (`head_pose`), relative to the neutral
frames. Eyeballs 23–26 (both yaws +left, both pitches +down): the iris centre's offset from the midpoint of its
eye corners, relative to the neutral face, as an angle on an eyeball of radius `EYEBALL_RADIUS_CM`.
"""

from __future__ import annotations

import csv
from functools import lru_cache
from importlib import resources

import numpy as np

# The FAPs `prepare` writes: jaw, inner lips, protrusion, chin, eyelids, eyeballs, brows, cheek lift, head,
# outer lips, nose. Not measurable from the mesh: 1–2 (high level), 29–30 (pupils), 39–40 (cheek puff, no depth
# cue), 43–47 (tongue), 65–68 (ears).
PREPARED_FAP_IDS: tuple[int, ...] = (
    *range(3, 27),
    *range(31, 39),
    41,
    42,
    48,
    49,
    50,
    *range(51, 61),
    *range(61, 65),
)
UNIDIRECTIONAL_FAP_IDS: tuple[int, ...] = (3, 14, 41, 42)
HEAD_ROTATION_FAP_IDS: tuple[int, ...] = (48, 49, 50)  # pitch, yaw, roll
EYEBALL_RADIUS_CM = 1.2  # an adult eyeball's radius (about 12 mm), in the canonical face's cm
# (FAP yaw, FAP pitch, iris centre, eye corners) for the face's left and right eye.
EYEBALLS: tuple[tuple[int, int, int, tuple[int, int]], ...] = ((23, 25, 473, (263, 362)), (24, 26, 468, (33, 133)))
AU_PER_RADIAN = 1e5

_DIRECTIONS: dict[str, tuple[float, float, float]] = {
    "left(+x)": (1.0, 0.0, 0.0),
    "right(-x)": (-1.0, 0.0, 0.0),
    "up(+y)": (0.0, 1.0, 0.0),
    "down(-y)": (0.0, -1.0, 0.0),
    "forward(+z)": (0.0, 0.0, 1.0),
}


def _read_tsv(name: str) -> list[dict[str, str]]:
    text = resources.files("speechface_training").joinpath("reference", name).read_text(encoding="utf-8")
    return list(csv.DictReader(text.splitlines(), delimiter="\t"))


@lru_cache(maxsize=1)
def translation_fap_table() -> dict[int, tuple[int, str, np.ndarray]]:
    """For each translation FAP of PREPARED_FAP_IDS: (landmark index, FAPU0 name, unit direction (3,))."""
    landmark_of_fdp = {row["fdp"]: row["mediapipe_idx"] for row in _read_tsv("fdps.tsv")}
    table = {}
    for row in _read_tsv("faps.tsv"):
        fap = int(row["fap"])
        if fap not in PREPARED_FAP_IDS or row["fapu"] == "AU":
            continue
        landmark = landmark_of_fdp.get(row["fdp"], "")
        if not landmark or row["positive_motion"] not in _DIRECTIONS:
            raise ValueError(f"FAP {fap}: no MediaPipe landmark or direction for FDP {row['fdp']} in the reference")
        table[fap] = (int(landmark), row["fapu"] + "0", np.asarray(_DIRECTIONS[row["positive_motion"]]))
    return table


def landmarks_to_faps(
    landmarks: np.ndarray,
    neutral: np.ndarray,
    fapu_cm: dict[str, float],
    head_pitch_yaw_roll_rad: np.ndarray,
    *,
    fap_ids: tuple[int, ...] = PREPARED_FAP_IDS,
) -> np.ndarray:
    """FAP values (T, len(fap_ids)) float32 in FAP units.

    landmarks: (T, 478, 3) cm, pose removed (NaN rows stay NaN); neutral: (478, 3) cm; fapu_cm: FAPU0 by name;
    head_pitch_yaw_roll_rad: (T, 3) relative to the neutral pose.
    """
    table = translation_fap_table()
    faps = np.empty((landmarks.shape[0], len(fap_ids)), dtype=np.float64)
    eyeball_angles = {}
    for yaw_fap, pitch_fap, iris, (corner_a, corner_b) in EYEBALLS:
        offset = landmarks[:, iris] - (landmarks[:, corner_a] + landmarks[:, corner_b]) / 2.0  # (T, 3)
        neutral_offset = neutral[iris] - (neutral[corner_a] + neutral[corner_b]) / 2.0
        shift = (offset - neutral_offset) / EYEBALL_RADIUS_CM
        eyeball_angles[yaw_fap] = np.arcsin(np.clip(shift[:, 0], -1.0, 1.0))  # toward +x = left
        eyeball_angles[pitch_fap] = np.arcsin(np.clip(-shift[:, 1], -1.0, 1.0))  # toward −y = down
    for column, fap in enumerate(fap_ids):
        if fap in HEAD_ROTATION_FAP_IDS:
            faps[:, column] = head_pitch_yaw_roll_rad[:, HEAD_ROTATION_FAP_IDS.index(fap)] * AU_PER_RADIAN
        elif fap in eyeball_angles:
            faps[:, column] = eyeball_angles[fap] * AU_PER_RADIAN
        elif fap in table:
            landmark, fapu_name, direction = table[fap]
            displacement = (landmarks[:, landmark] - neutral[landmark]) @ direction  # (T,) cm
            faps[:, column] = 1024.0 * displacement / fapu_cm[fapu_name]
        else:
            raise ValueError(f"FAP {fap} cannot be measured from face-mesh landmarks; choose from {PREPARED_FAP_IDS}")
        if fap in UNIDIRECTIONAL_FAP_IDS:
            faps[:, column] = np.maximum(faps[:, column], 0.0)  # NaN stays NaN
    return faps.astype(np.float32)
