import numpy as np
import pytest

from speechface_training.dataset import (
    Augmentation,
    DatasetError,
    FeatureCache,
    WindowTiming,
    clip_pairs,
    concatenate_pairs,
    draw_augmentations,
    interpolate_track,
    nearest_patterns,
    select_fap_columns,
)
from speechface_training.runtime import assemble_windows, centre_feature_frames

TIMING = WindowTiming(
    sample_rate_hz=8000.0, window_samples=200, hop_samples=80, past_frames=3, future_frames=2, output_frame_rate_hz=25
)


def _frames_of(samples: np.ndarray) -> np.ndarray:
    """A stand-in extractor: frame i's feature is its mean sample (the frame layout is the contract's)."""
    count = max(0, (len(samples) - 200) // 80 + 1)
    return np.array([[samples[i * 80 : i * 80 + 200].mean()] for i in range(count)]).reshape(count, 1)


def test_targets_interpolate_between_video_frames_and_never_invent_lost_ones():
    times = np.array([0.0, 0.04, 0.08, 0.12])
    values = np.array([[0.0], [4.0], [8.0], [12.0]])
    valid = np.array([True, True, False, True])
    out, ok = interpolate_track(times, values, valid, np.array([0.0, 0.02, 0.06, 0.11, 0.2]))
    assert ok.tolist() == [True, True, False, False, False]
    np.testing.assert_allclose(out[:2, 0], [0.0, 2.0], atol=1e-6)
    assert np.all(np.isnan(out[2:]))


def test_clean_pairs_use_the_runtime_windows_and_targets_at_the_output_times():
    rate = 8000
    samples = np.random.default_rng(0).uniform(-0.5, 0.5, rate)  # 1 s at the feature rate
    frame_times = np.arange(25) / 25.0  # a 25 fps "video" whose FAP 3 is 100·t
    pairs = clip_pairs(name="c", samples=samples, audio_rate_hz=rate, frame_times_s=frame_times,
                       faps=(100 * frame_times)[:, None], valid=np.ones(25, dtype=bool), timing=TIMING,
                       augmentation=Augmentation(), extract=_frames_of, cache=None)  # fmt: skip
    assert pairs.targets.shape == (25, 1)
    np.testing.assert_allclose(pairs.targets[:, 0], 100 * np.arange(25) / 25, atol=1e-4)
    centres = centre_feature_frames(25, frame_rate_hz=25, sample_rate_hz=rate, window=200, hop=80)
    assert pairs.centres.tolist() == centres.tolist()
    expected = assemble_windows(pairs.features, centres, past_frames=3, future_frames=2)
    np.testing.assert_array_equal(pairs.features[pairs.window_index], expected)


def test_a_speed_perturbation_time_scales_the_targets():
    rate = 8000
    samples = np.random.default_rng(1).uniform(-0.5, 0.5, 2 * rate)
    frame_times = np.arange(50) / 25.0
    faster = Augmentation(speed_factor=1.25)
    pairs = clip_pairs(name="c", samples=samples, audio_rate_hz=rate, frame_times_s=frame_times,
                       faps=frame_times[:, None], valid=np.ones(50, dtype=bool), timing=TIMING,
                       augmentation=faster, extract=_frames_of, cache=None)  # fmt: skip
    assert len(pairs.targets) == 40  # 2 s played 1.25x faster last 1.6 s
    valid = pairs.valid
    np.testing.assert_allclose(pairs.targets[valid, 0], (np.arange(40) / 25 * 1.25)[valid], atol=1e-4)


def test_each_augmentation_changes_the_signal_the_way_it_says():
    rng = np.random.default_rng(2)
    rate = 16_000
    t = np.arange(rate) / rate
    speech_like = 0.3 * np.sin(2 * np.pi * 200 * t) + 0.05 * rng.standard_normal(rate)
    quieter, read_rate = Augmentation(gain_db=-20.0).apply(speech_like, rate)
    assert read_rate == rate
    np.testing.assert_allclose(quieter, speech_like * 0.1, atol=1e-9)
    noisy, _ = Augmentation(noise_snr_db=10.0, seed=3).apply(speech_like, rate)
    snr_db = 10 * np.log10(np.mean(speech_like**2) / np.mean((noisy - speech_like) ** 2))
    assert snr_db == pytest.approx(10.0, abs=0.5)
    reverberant, _ = Augmentation(reverb_rt60_s=0.5, seed=4).apply(speech_like, rate)
    assert np.mean((reverberant - speech_like) ** 2) > 0.01 * np.mean(speech_like**2)
    telephone, _ = Augmentation(band_hz=(300.0, 3400.0)).apply(np.sin(2 * np.pi * 100 * t), rate)
    assert np.sqrt(np.mean(telephone[4000:] ** 2)) < 0.1 * np.sqrt(0.5)  # 100 Hz is stopped
    _, shifted_rate = Augmentation(speed_factor=1.1).apply(speech_like, 44_100)
    assert shifted_rate == 48_500.0  # rounded to 100 Hz


def test_augmentations_are_fixed_by_their_seed_and_keyed_for_the_cache():
    assert draw_augmentations(3, seed=7) == draw_augmentations(3, seed=7)
    keys = {a.key() for a in draw_augmentations(5, seed=7)}
    assert len(keys) == 5 and "clean" not in keys
    assert Augmentation().key() == "clean"


def test_the_feature_cache_computes_once(tmp_path):
    cache = FeatureCache(tmp_path, {"preset": "x"})
    calls = []

    def compute():
        calls.append(1)
        return np.ones((3, 2))

    first = cache.get("clip", "clean", compute)
    second = cache.get("clip", "clean", compute)
    assert len(calls) == 1
    np.testing.assert_array_equal(first, second)


def test_missing_faps_and_empty_data_get_clear_errors():
    with pytest.raises(DatasetError, match=r"no FAPs \[48\]"):
        select_fap_columns([3, 4, 5], [3, 48])
    assert select_fap_columns([3, 4, 5], [5, 3]) == [2, 0]
    with pytest.raises(DatasetError, match="no valid training pairs"):
        concatenate_pairs([], lambda x: x)


def test_frames_go_to_their_nearest_pattern():
    centroids = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]])
    assert nearest_patterns(np.array([[1.0, 1.0], [9.0, 2.0], [2.0, 7.0]]), centroids).tolist() == [0, 1, 2]
