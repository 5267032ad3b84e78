"""Find a clip's neutral face and measure its FAPU.

Choice: the neutral face is measured **per clip** (a folder of videos carries no speaker labels, and lighting,
distance and tracker bias change from clip to clip; after head-pose removal every clip is in the canonical face's
cm, so per-clip FAPU of one speaker agree to a few per cent — `prepare` reports their spread).

Neutral frames: valid frames that are silent by audio energy (RMS over one frame interval centred on the frame
within `silence_margin_db` of the clip's quietest frames, its 5th percentile) and whose eyes are open (eye
opening ≥ `min_eye_open_fraction` of the clip's median: no blinks), of which the `closed_fraction` with the
smallest inner-lip gap (landmarks 13–14) — MPEG-4's neutral has the lips in contact. At least
`min_neutral_frames` are taken; a clip with fewer silent frames falls back to the most-closed open-eyed frames
of the whole clip (`method = "closed"` instead of `"silent_closed"`). The neutral face is the per-coordinate
median of those frames.

FAPU0 (cm), as in reference/NOTES.md §2 and §7.4, with the FDP → landmark map of fdps.tsv:
IRISD0 = mean of (386.y − 374.y, 159.y − 145.y) (the lid opening, equal to the iris diameter on a neutral face);
ES0 = 473.x − 468.x (pupils); ENS0 = mean(473.y, 468.y) − 2.y (pupils to nose base 9.15);
MNS0 = 2.y − 13.y (nose base to the inner upper lip 2.2); MW0 = 291.x − 61.x (outer lip corners).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from speechface_training.video.prepared_dataset import FAPU_NAMES

UPPER_INNER_LIP, LOWER_INNER_LIP = 13, 14
LEFT_UPPER_LID, LEFT_LOWER_LID, RIGHT_UPPER_LID, RIGHT_LOWER_LID = 386, 374, 159, 145
LEFT_PUPIL, RIGHT_PUPIL = 473, 468
NOSE_BASE = 2
LEFT_OUTER_LIP_CORNER, RIGHT_OUTER_LIP_CORNER = 291, 61


class NeutralFaceError(ValueError):
    """No usable neutral face in a clip."""


@dataclass(frozen=True)
class NeutralSettings:
    silence_margin_db: float = 10.0  # dB above the clip's 5th-percentile frame energy that still counts as silent
    min_eye_open_fraction: float = 0.7  # of the median eye opening; below it a frame is a blink, not neutral
    closed_fraction: float = 0.3  # of the silent frames, the share with the smallest lip gap
    min_neutral_frames: int = 5  # frames


@dataclass(frozen=True)
class NeutralFace:
    landmarks: np.ndarray  # (478, 3) cm
    frames: np.ndarray  # (K,) int frame indices
    method: str  # "silent_closed" or "closed"
    fapu_cm: dict[str, float]


def frame_energy_db(samples: np.ndarray, sample_rate_hz: int, frame_times_s: np.ndarray, fps: float) -> np.ndarray:
    """RMS energy (dB re full scale) of the audio in one frame interval centred on each frame time; (T,)."""
    half_window = max(1, int(round(sample_rate_hz / fps / 2)))
    centres = np.round(frame_times_s * sample_rate_hz).astype(int)  # (T,) samples
    energy = np.empty(frame_times_s.size)
    for index, centre in enumerate(centres):
        segment = samples[max(0, centre - half_window) : max(0, centre + half_window)]
        energy[index] = np.sqrt(np.mean(segment.astype(np.float64) ** 2)) if segment.size else 0.0
    return 20.0 * np.log10(np.maximum(energy, 1e-6))


def lip_gap_cm(landmarks: np.ndarray) -> np.ndarray:
    """Inner-lip gap 13.y − 14.y for (T, 478, 3) → (T,)."""
    return landmarks[:, UPPER_INNER_LIP, 1] - landmarks[:, LOWER_INNER_LIP, 1]


def eye_opening_cm(landmarks: np.ndarray) -> np.ndarray:
    """Mean lid opening of both eyes for (T, 478, 3) → (T,)."""
    left = landmarks[:, LEFT_UPPER_LID, 1] - landmarks[:, LEFT_LOWER_LID, 1]
    right = landmarks[:, RIGHT_UPPER_LID, 1] - landmarks[:, RIGHT_LOWER_LID, 1]
    return (left + right) / 2.0


def measure_fapu_cm(neutral: np.ndarray) -> dict[str, float]:
    """FAPU0 of a neutral face (478, 3) in cm; raises NeutralFaceError if any is not positive."""
    fapu = {
        "IRISD0": float(eye_opening_cm(neutral[None])[0]),
        "ES0": float(neutral[LEFT_PUPIL, 0] - neutral[RIGHT_PUPIL, 0]),
        "ENS0": float((neutral[LEFT_PUPIL, 1] + neutral[RIGHT_PUPIL, 1]) / 2.0 - neutral[NOSE_BASE, 1]),
        "MNS0": float(neutral[NOSE_BASE, 1] - neutral[UPPER_INNER_LIP, 1]),
        "MW0": float(neutral[LEFT_OUTER_LIP_CORNER, 0] - neutral[RIGHT_OUTER_LIP_CORNER, 0]),
    }
    assert tuple(fapu) == FAPU_NAMES
    bad = [f"{name} = {value:.3f} cm" for name, value in fapu.items() if not value > 0]
    if bad:
        raise NeutralFaceError(f"the neutral face gives non-positive FAPU ({', '.join(bad)}): the face is not frontal")
    return fapu


def find_neutral_face(
    landmarks: np.ndarray, valid: np.ndarray, energy_db: np.ndarray, settings: NeutralSettings
) -> NeutralFace:
    """landmarks (T, 478, 3) cm pose-removed (NaN where invalid), valid (T,), energy_db (T,)."""
    valid_indices = np.flatnonzero(valid)
    if valid_indices.size < settings.min_neutral_frames:
        raise NeutralFaceError(
            f"a face was found on only {valid_indices.size} frames; "
            f"need {settings.min_neutral_frames} for a neutral face"
        )
    eyes = eye_opening_cm(landmarks[valid_indices])
    open_eyed = valid_indices[eyes >= settings.min_eye_open_fraction * np.median(eyes)]
    quiet_db = np.percentile(energy_db, 5)
    silent = open_eyed[energy_db[open_eyed] <= quiet_db + settings.silence_margin_db]
    method = "silent_closed"
    candidates = silent
    if silent.size < settings.min_neutral_frames:
        method, candidates = "closed", open_eyed
    if candidates.size < settings.min_neutral_frames:
        candidates = valid_indices
    take = min(
        candidates.size, max(settings.min_neutral_frames, int(round(settings.closed_fraction * candidates.size)))
    )
    chosen = candidates[np.argsort(lip_gap_cm(landmarks[candidates]), kind="stable")[:take]]
    chosen.sort()
    neutral = np.median(landmarks[chosen], axis=0)  # (478, 3)
    return NeutralFace(landmarks=neutral, frames=chosen, method=method, fapu_cm=measure_fapu_cm(neutral))
