"""Prepare one video: decode → track → remove head pose → neutral face and FAPU → FAPs → clips/NAME.npz + wav.

Head pose is removed in two passes. Pass 1 fits every frame onto MediaPipe's canonical face, which puts the
landmarks in its cm and lets us find the neutral frames. Pass 2 fits every frame onto this clip's own neutral
face (its rigid landmarks in the canonical frame): the speaker's face shape differs from the canonical one, so
this makes the rigid residual measure tracking error and non-rigid motion only, and makes the head rotation
relative to the neutral pose.

Per-frame confidence = exp(−(r / confidence_residual_scale_cm)²), r = pass 2's weighted RMS rigid residual (cm):
rigid points that do not keep their shape mean a poor track (occlusion, blur, extreme pose).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from speechface_training.atomic import atomic_writer
from speechface_training.video.decode import VideoFileError, decode_frames, extract_audio, probe_video
from speechface_training.video.head_pose import canonical_face_cm, remove_head_pose, rotation_to_pitch_yaw_roll
from speechface_training.video.landmarks_to_faps import PREPARED_FAP_IDS, landmarks_to_faps
from speechface_training.video.neutral import (
    NeutralFaceError,
    NeutralSettings,
    find_neutral_face,
    frame_energy_db,
    measure_fapu_cm,
)
from speechface_training.video.prepared_dataset import FAPU_NAMES, LANDMARK_COUNT
from speechface_training.video.tracking import TrackingSettings, count_faces, track_landmarks


@dataclass(frozen=True)
class PrepareSettings:
    """Everything that changes a prepared clip; its JSON is recorded in the manifest and hashed as the cache key."""

    tracking: TrackingSettings = field(default_factory=TrackingSettings)
    neutral: NeutralSettings = field(default_factory=NeutralSettings)
    drop_jaw_adjacent_rigid_landmarks: bool = True  # leave 136/365 out of the pose fit (they move with the jaw)
    confidence_residual_scale_cm: float = 0.15  # rigid residual (cm) where confidence is 1/e; GRID s1 median 0.05
    several_faces_min_share: float = 0.5  # of the probed frames with a face; at or above it → several_faces
    fap_ids: tuple[int, ...] = PREPARED_FAP_IDS

    def to_json(self) -> dict:
        return json.loads(json.dumps(asdict(self)))


@dataclass(frozen=True)
class PreparedClipSummary:
    """The clip's manifest entry (JSON-ready)."""

    entry: dict


def _fail(path: Path, code: str, reason: str) -> VideoFileError:
    return VideoFileError(path, code, reason)


def prepare_clip(source: Path, out_dir: Path, name: str, settings: PrepareSettings) -> dict:
    """Prepare `source` into out_dir/clips/NAME.npz and out_dir/audio/NAME.wav; return its manifest entry.

    Raises VideoFileError (with a failure code) for files that cannot be prepared.
    """
    probe = probe_video(source)
    wav_path = out_dir / "audio" / f"{name}.wav"
    samples, sample_rate_hz = extract_audio(source, wav_path)
    frames = decode_frames(source, probe)  # (T, H, W, 3) uint8
    frame_count = frames.shape[0]

    faces_per_probe = count_faces(frames, settings.tracking)
    probes_with_face = [count for count in faces_per_probe if count > 0]
    several = [count for count in probes_with_face if count > 1]
    if probes_with_face and len(several) >= settings.several_faces_min_share * len(probes_with_face):
        raise _fail(
            source,
            "several_faces",
            f"shows {max(several)} faces on {len(several)} of {len(faces_per_probe)} probed frames; "
            "crop the video to the one speaking face",
        )
    landmarks_px, valid = track_landmarks(frames, settings.tracking)  # (T, 478, 3) px, (T,)
    del frames
    if not valid.any():
        raise _fail(source, "no_face", f"no face was found on any of its {frame_count} frames")

    drop = settings.drop_jaw_adjacent_rigid_landmarks
    tracked = landmarks_px[valid]  # (V, 478, 3)
    # Pass 1: onto the canonical face.
    canonical_aligned = np.full((frame_count, LANDMARK_COUNT, 3), np.nan)
    canonical_aligned[valid], _, _ = remove_head_pose(tracked, canonical_face_cm(), drop_jaw_adjacent=drop)
    energy_db = frame_energy_db(samples, sample_rate_hz, probe.frame_times_s, probe.fps)  # (T,)
    try:
        neutral_pass1 = find_neutral_face(canonical_aligned, valid, energy_db, settings.neutral)
    except NeutralFaceError as error:
        raise _fail(source, "too_few_frames", str(error)) from error
    # Pass 2: onto this clip's neutral face.
    landmarks = np.full((frame_count, LANDMARK_COUNT, 3), np.nan)
    rotation = np.full((frame_count, 3, 3), np.nan)
    residual_cm = np.full(frame_count, np.nan)
    landmarks[valid], rotation[valid], residual_cm[valid] = remove_head_pose(
        tracked, neutral_pass1.landmarks, drop_jaw_adjacent=drop
    )
    neutral_frames = neutral_pass1.frames
    neutral_landmarks = np.median(landmarks[neutral_frames], axis=0)  # (478, 3) cm
    try:
        fapu_cm = measure_fapu_cm(neutral_landmarks)
    except NeutralFaceError as error:
        raise _fail(source, "no_face", str(error)) from error
    head_rad = np.full((frame_count, 3), np.nan)
    head_rad[valid] = rotation_to_pitch_yaw_roll(rotation[valid])
    head_rad -= np.median(head_rad[neutral_frames], axis=0)
    faps = landmarks_to_faps(landmarks, neutral_landmarks, fapu_cm, head_rad, fap_ids=settings.fap_ids)
    confidence = np.where(
        valid, np.exp(-((np.nan_to_num(residual_cm) / settings.confidence_residual_scale_cm) ** 2)), 0
    )

    clips_dir = out_dir / "clips"
    clips_dir.mkdir(parents=True, exist_ok=True)
    with atomic_writer(clips_dir / f"{name}.npz") as handle:
        np.savez_compressed(
            handle,
            faps=faps,
            fap_ids=np.asarray(settings.fap_ids, dtype=np.int16),
            valid=valid,
            confidence=confidence.astype(np.float32),
            rigid_residual_cm=residual_cm.astype(np.float32),
            frame_times_s=probe.frame_times_s.astype(np.float64),
            fps=np.float64(probe.fps),
            fapu=np.asarray([fapu_cm[key] for key in FAPU_NAMES], dtype=np.float32),
            fapu_names=np.asarray(FAPU_NAMES),
            landmarks=landmarks.astype(np.float16),
            neutral_landmarks=neutral_landmarks.astype(np.float32),
            neutral_frames=neutral_frames.astype(np.int32),
            head_rotation_rad=head_rad.astype(np.float32),
        )
    return {
        "name": name,
        "source": source.name,
        "frames": int(frame_count),
        "valid_frames": int(valid.sum()),
        "fps": float(probe.fps),
        "duration_s": float(samples.size / sample_rate_hz),
        "audio_sample_rate_hz": int(sample_rate_hz),
        "audio_samples": int(samples.size),
        "fapu": fapu_cm,
        "neutral_method": neutral_pass1.method,
        "neutral_frame_count": int(neutral_frames.size),
        "median_confidence": float(np.median(confidence[valid])),
        "npz": f"clips/{name}.npz",
        "wav": f"audio/{name}.wav",
    }
