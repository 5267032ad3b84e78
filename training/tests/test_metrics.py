import numpy as np
import pytest

from speechface_training.metrics import (
    MetricError,
    best_lag,
    error_square,
    lagged_correlation,
    nearest_pattern,
    pearson_r,
    rms_frame_error,
    rmse_per_column,
)


def test_error_square_matches_a_hand_computed_case():
    truth = np.array([[3.0, 0.0], [0.0, 4.0]])  # ||X||_F = 5
    estimate = np.array([[3.0, 1.0], [2.0, 4.0]])  # residual [[0, -1], [-2, 0]]: ||X - Y||_F = sqrt(5)
    assert error_square(truth, estimate) == pytest.approx(np.sqrt(5.0) / 5.0, abs=1e-12)
    # rms frame error: sqrt(mean(1, 4)) = sqrt(2.5)
    assert rms_frame_error(truth, estimate) == pytest.approx(np.sqrt(2.5), abs=1e-12)


def test_error_square_is_zero_for_a_perfect_estimate_and_one_for_the_neutral_face():
    truth = np.random.default_rng(0).normal(size=(50, 6))
    assert error_square(truth, truth) == pytest.approx(0.0, abs=1e-12)
    assert error_square(truth, np.zeros_like(truth)) == pytest.approx(1.0, abs=1e-12)


def test_error_square_refuses_an_all_zero_truth_and_mismatched_shapes():
    with pytest.raises(MetricError, match="all zeros"):
        error_square(np.zeros((3, 2)), np.ones((3, 2)))
    with pytest.raises(MetricError, match="same shape"):
        error_square(np.ones((3, 2)), np.ones((2, 3)))
    with pytest.raises(MetricError, match="NaN"):
        error_square(np.array([[np.nan]]), np.array([[1.0]]))


def test_rmse_per_column_is_per_fap():
    truth = np.zeros((4, 2))
    estimate = np.array([[1.0, 0.0], [-1.0, 0.0], [1.0, 2.0], [-1.0, 2.0]])
    np.testing.assert_allclose(rmse_per_column(truth, estimate), [1.0, np.sqrt(2.0)], atol=1e-12)


def test_pearson_r_of_identical_tracks_is_one_and_of_a_constant_is_undefined():
    track = np.sin(np.linspace(0, 6, 40))
    assert pearson_r(track, track) == pytest.approx(1.0, abs=1e-12)
    assert pearson_r(track, -2.0 * track + 3.0) == pytest.approx(-1.0, abs=1e-12)
    assert pearson_r(track, np.full(40, 5.0)) is None


def test_the_offset_of_a_track_delayed_by_two_frames_is_plus_two_frames():
    rng = np.random.default_rng(1)
    reference = np.convolve(rng.normal(size=120), np.ones(3) / 3, mode="same")
    follower = np.concatenate([np.zeros(2), reference[:-2]])  # follower[t] = reference[t - 2]
    assert best_lag(*lagged_correlation(reference, follower, max_lag_frames=5)) == 2
    assert best_lag(*lagged_correlation(follower, reference, max_lag_frames=5)) == -2


def test_the_offset_of_a_constant_track_is_undefined():
    lags, covariances, normalisers = lagged_correlation(np.ones(20), np.arange(20.0), max_lag_frames=3)
    assert best_lag(lags, covariances, normalisers) is None
    # A constant that float rounding makes "almost" constant (a tiled mean) is constant too.
    almost = np.full(20, np.mean([0.1, 0.2, 0.7]) * 1e3)
    assert best_lag(*lagged_correlation(almost, np.arange(20.0), max_lag_frames=3)) is None
    assert pearson_r(np.arange(20.0), almost) is None


def test_nearest_pattern_picks_the_closest_centroid():
    centroids = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]])
    frames = np.array([[1.0, 1.0], [9.0, -1.0], [2.0, 7.0]])
    np.testing.assert_array_equal(nearest_pattern(frames, centroids), [0, 1, 2])
