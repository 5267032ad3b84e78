import numpy as np
import pytest

from speechface_training.video.head_pose import canonical_face_cm
from speechface_training.video.neutral import (
    NeutralFaceError,
    NeutralSettings,
    eye_opening_cm,
    find_neutral_face,
    frame_energy_db,
    lip_gap_cm,
    measure_fapu_cm,
)

CANONICAL = canonical_face_cm()


def test_fapu_of_the_canonical_face_matches_the_reference_notes():
    # reference/NOTES.md §5: ES0 6.36, ENS0 4.72, MNS0 1.91, MW0 4.91, IRISD0 0.67 (cm)
    fapu = measure_fapu_cm(CANONICAL)
    expected = {"IRISD0": 0.67, "ES0": 6.36, "ENS0": 4.72, "MNS0": 1.91, "MW0": 4.91}
    for name, value in expected.items():
        assert fapu[name] == pytest.approx(value, abs=0.01), name


def test_a_mirrored_face_is_refused_as_non_frontal():
    mirrored = CANONICAL * np.array([-1.0, 1.0, 1.0])
    with pytest.raises(NeutralFaceError, match="ES0"):
        measure_fapu_cm(mirrored)


def test_frame_energy_follows_the_audio_around_each_frame_time():
    rate_hz, fps = 16000, 25.0
    samples = np.zeros(rate_hz, dtype=np.float32)  # 1 s
    samples[8000:12000] = 0.5 * np.sin(np.linspace(0, 400 * np.pi, 4000))  # a tone from 0.5 to 0.75 s
    times = np.arange(25) / fps
    energy = frame_energy_db(samples, rate_hz, times, fps)
    assert energy.shape == (25,)
    assert energy[15] == pytest.approx(20 * np.log10(0.5 / np.sqrt(2)), abs=0.2)  # t = 0.6 s, inside
    assert energy[5] < -100  # t = 0.2 s, digital silence


def _clip(frames: int, *, speaking: slice, blink: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    landmarks = np.repeat(CANONICAL[None], frames, axis=0) + rng.normal(0, 0.002, size=(frames, 478, 3))
    energy_db = np.full(frames, -60.0)
    energy_db[speaking] = -15.0
    landmarks[speaking, 14, 1] -= 0.5  # the mouth opens while speaking
    landmarks[:, 14, 1] -= np.linspace(0.0, 0.1, frames)  # the rest gap widens slowly: later frames less closed
    landmarks[blink, [386, 159], 1] -= 0.6  # a blink in the silence
    return landmarks, np.ones(frames, dtype=bool), energy_db


def test_neutral_frames_are_silent_closed_mouthed_and_not_blinks():
    landmarks, valid, energy_db = _clip(60, speaking=slice(15, 45), blink=2)
    neutral = find_neutral_face(landmarks, valid, energy_db, NeutralSettings())
    assert neutral.method == "silent_closed"
    assert len(neutral.frames) >= 5
    assert not np.isin(neutral.frames, np.arange(15, 45)).any()  # no speech
    assert 2 not in neutral.frames  # no blink
    assert neutral.frames.max() < 15  # the most closed silent frames are the early ones
    assert lip_gap_cm(neutral.landmarks[None])[0] == pytest.approx(lip_gap_cm(CANONICAL[None])[0], abs=0.05)
    assert eye_opening_cm(neutral.landmarks[None])[0] == pytest.approx(0.67, abs=0.01)


def test_a_clip_without_silence_falls_back_to_the_most_closed_frames():
    landmarks, valid, energy_db = _clip(30, speaking=slice(0, 30), blink=3)
    energy_db += np.linspace(0, 40, 30)  # steadily louder: only the first frames are near the quietest
    neutral = find_neutral_face(landmarks, valid, energy_db, NeutralSettings(silence_margin_db=0.5))
    assert neutral.method == "closed"
    assert len(neutral.frames) >= 5


def test_invalid_frames_are_never_neutral_and_too_few_faces_is_an_error():
    landmarks, valid, energy_db = _clip(40, speaking=slice(20, 40), blink=30)
    valid[:10] = False
    landmarks[:10] = np.nan
    neutral = find_neutral_face(landmarks, valid, energy_db, NeutralSettings())
    assert neutral.frames.min() >= 10 and np.isfinite(neutral.landmarks).all()
    valid[:] = False
    valid[:3] = True
    with pytest.raises(NeutralFaceError, match="only 3 frames"):
        find_neutral_face(landmarks, valid, energy_db, NeutralSettings())
