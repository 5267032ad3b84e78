"""Track the 478 MediaPipe face-mesh landmarks (legacy `solutions.face_mesh`, iris refinement, offline).

Landmarks come back in MPEG-4 axes and pixel units: x_px = x·W (image right = the face's left for an unmirrored
camera), y_px = −y·H (up), z_px = −z·W (toward the camera; MediaPipe's z is on the x scale, larger = farther).
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from speechface_training.video.prepared_dataset import LANDMARK_COUNT


@dataclass(frozen=True)
class TrackingSettings:
    min_detection_confidence: float = 0.5  # MediaPipe face detector threshold (its default)
    min_tracking_confidence: float = 0.5  # below this the tracker re-detects (its default)
    face_count_probe_frames: int = 5  # frames, evenly spaced, searched for a second face
    face_count_max_faces: int = 4  # faces looked for on those frames


def _quiet_mediapipe() -> None:
    # glog/TFLite chatter on every FaceMesh creation would bury the progress bar.
    os.environ.setdefault("GLOG_minloglevel", "2")
    os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")


def _to_mpeg_axes(face_landmarks, *, width: int, height: int) -> np.ndarray:
    points = np.array([(p.x, p.y, p.z) for p in face_landmarks.landmark], dtype=np.float64)  # (478, 3)
    return np.stack([points[:, 0] * width, -points[:, 1] * height, -points[:, 2] * width], axis=1)


def count_faces(frames: np.ndarray, settings: TrackingSettings) -> list[int]:
    """Faces found (up to face_count_max_faces) on evenly spaced frames of (T, H, W, 3) uint8 RGB."""
    _quiet_mediapipe()
    import mediapipe as mp

    indices = np.linspace(0, frames.shape[0] - 1, num=min(settings.face_count_probe_frames, frames.shape[0]))
    counts = []
    with mp.solutions.face_mesh.FaceMesh(
        static_image_mode=True,
        max_num_faces=settings.face_count_max_faces,
        refine_landmarks=False,
        min_detection_confidence=settings.min_detection_confidence,
    ) as face_mesh:
        for index in np.unique(indices.round().astype(int)):
            result = face_mesh.process(np.ascontiguousarray(frames[index]))
            counts.append(len(result.multi_face_landmarks or []))
    return counts


def track_landmarks(frames: np.ndarray, settings: TrackingSettings) -> tuple[np.ndarray, np.ndarray]:
    """Landmarks (T, 478, 3) float64 in MPEG-4 axes, pixels, NaN where no face; and found (T,) bool."""
    _quiet_mediapipe()
    import mediapipe as mp

    count, height, width = frames.shape[0], frames.shape[1], frames.shape[2]
    landmarks = np.full((count, LANDMARK_COUNT, 3), np.nan)  # (T, 478, 3)
    found = np.zeros(count, dtype=bool)  # (T,)
    with mp.solutions.face_mesh.FaceMesh(
        static_image_mode=False,
        max_num_faces=1,
        refine_landmarks=True,
        min_detection_confidence=settings.min_detection_confidence,
        min_tracking_confidence=settings.min_tracking_confidence,
    ) as face_mesh:
        for index in range(count):
            result = face_mesh.process(np.ascontiguousarray(frames[index]))
            if result.multi_face_landmarks:
                landmarks[index] = _to_mpeg_axes(result.multi_face_landmarks[0], width=width, height=height)
                found[index] = True
    return landmarks, found
