"""Remove head pose: a weighted similarity (Procrustes/Umeyama) fit of each frame's rigid landmarks onto a target.

The rigid landmarks and their weights are MediaPipe's own (`reference/geometry_pipeline_metadata_landmarks.pbtxt`,
33 ids). By default we drop 136 and 365: they sit on the jaw line and move when the mouth opens, which would
let speech tilt the fitted head. The canonical face is `reference/face_model_with_iris.obj` (478 vertices: the
468 of `canonical_face_model.obj` plus the two irises), in cm with +x the face's left, +y up, +z forward.

For one frame with points p_i (rigid ids) and target c_i, the fit finds scale s, rotation R and translation t
minimising Σ w_i ‖s R p_i + t − c_i‖². The head's rotation in the camera is then R^T; with the MPEG-4 axes,
positive rotations about +x, +y, +z are exactly FAP 48 pitch (+down), 49 yaw (+left), 50 roll (+right).
"""

from __future__ import annotations

import re
from functools import lru_cache
from importlib import resources

import numpy as np

JAW_ADJACENT_RIGID_IDS: tuple[int, ...] = (136, 365)


def _reference_text(name: str) -> str:
    return resources.files("speechface_training").joinpath("reference", name).read_text(encoding="utf-8")


@lru_cache(maxsize=1)
def canonical_face_cm() -> np.ndarray:
    """The canonical face with irises, (478, 3) float64, cm, MPEG-4 axes (vertex i is landmark i)."""
    vertices = [
        [float(value) for value in line.split()[1:4]]
        for line in _reference_text("face_model_with_iris.obj").splitlines()
        if line.startswith("v ")
    ]
    return np.asarray(vertices, dtype=np.float64)


@lru_cache(maxsize=2)
def rigid_landmark_basis(*, drop_jaw_adjacent: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """MediaPipe's Procrustes basis: landmark ids (N,) int and weights (N,) float64 summing to 1."""
    pairs = re.findall(
        r"procrustes_landmark_basis \{ landmark_id: (\d+) weight: ([0-9.eE+-]+) \}",
        _reference_text("geometry_pipeline_metadata_landmarks.pbtxt"),
    )
    ids = np.array([int(landmark) for landmark, _ in pairs])
    weights = np.array([float(weight) for _, weight in pairs])
    if drop_jaw_adjacent:
        keep = ~np.isin(ids, JAW_ADJACENT_RIGID_IDS)
        ids, weights = ids[keep], weights[keep]
    return ids, weights / weights.sum()


def fit_similarity(
    source: np.ndarray, target: np.ndarray, weights: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Weighted similarity fits of many frames at once (Umeyama 1991, with weights).

    source: (T, N, 3) points per frame; target: (N, 3); weights: (N,) summing to 1.
    Returns scale (T,), rotation (T, 3, 3) and translation (T, 3) with target ≈ s·R·source + t.
    """
    source_mean = np.einsum("n,tnk->tk", weights, source)  # (T, 3)
    target_mean = weights @ target  # (3,)
    source_centred = source - source_mean[:, None, :]  # (T, N, 3)
    target_centred = target - target_mean  # (N, 3)
    covariance = np.einsum("n,ni,tnj->tij", weights, target_centred, source_centred)  # (T, 3, 3)
    u, singular, vt = np.linalg.svd(covariance)
    reflection = np.sign(np.linalg.det(u @ vt))  # (T,) −1 where the best orthogonal map is a reflection
    correction = np.ones((source.shape[0], 3))
    correction[:, 2] = reflection
    rotation = u @ (correction[:, :, None] * vt)  # (T, 3, 3)
    source_variance = np.einsum("n,tnk,tnk->t", weights, source_centred, source_centred)  # (T,)
    scale = (singular * correction).sum(axis=1) / source_variance  # (T,)
    translation = target_mean - scale[:, None] * np.einsum("tij,tj->ti", rotation, source_mean)  # (T, 3)
    return scale, rotation, translation


def apply_similarity(points: np.ndarray, scale: np.ndarray, rotation: np.ndarray, translation: np.ndarray):
    """s·R·p + t for points (T, M, 3); returns (T, M, 3)."""
    return scale[:, None, None] * np.einsum("tij,tmj->tmi", rotation, points) + translation[:, None, :]


def remove_head_pose(
    landmarks: np.ndarray, target: np.ndarray, *, drop_jaw_adjacent: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Align every frame's landmarks onto `target` by their rigid landmarks.

    landmarks: (T, 478, 3) any units, MPEG-4 axes, no NaN; target: (478, 3) cm.
    Returns the aligned landmarks (T, 478, 3) cm, the head rotation (T, 3, 3) (camera ← target frame), and the
    weighted RMS residual of the rigid landmarks (T,) cm.
    """
    ids, weights = rigid_landmark_basis(drop_jaw_adjacent=drop_jaw_adjacent)
    scale, rotation, translation = fit_similarity(landmarks[:, ids], target[ids], weights)
    aligned = apply_similarity(landmarks, scale, rotation, translation)  # (T, 478, 3)
    squared_error = ((aligned[:, ids] - target[ids]) ** 2).sum(axis=2)  # (T, N)
    residual_cm = np.sqrt(squared_error @ weights)  # (T,)
    return aligned, np.transpose(rotation, (0, 2, 1)), residual_cm


def rotation_to_pitch_yaw_roll(rotation: np.ndarray) -> np.ndarray:
    """Head rotations (T, 3, 3) → (T, 3) radians: pitch about +x, yaw about +y, roll about +z.

    Decomposed as R = R_y(yaw) · R_x(pitch) · R_z(roll) (yaw outermost, as a neck turns); for the small angles of
    talking heads the order hardly matters.
    """
    pitch = np.arcsin(np.clip(-rotation[:, 1, 2], -1.0, 1.0))
    yaw = np.arctan2(rotation[:, 0, 2], rotation[:, 2, 2])
    roll = np.arctan2(rotation[:, 1, 0], rotation[:, 1, 1])
    return np.stack([pitch, yaw, roll], axis=1)
