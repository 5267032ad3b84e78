import numpy as np
import pytest

from speechface_training.isodata import IsodataConfig, IsodataError, isodata


def _blobs(centres, per_blob, spread, seed=0):
    rng = np.random.default_rng(seed)
    centres = np.asarray(centres, dtype=float)
    samples = np.concatenate([c + spread * rng.standard_normal((per_blob, centres.shape[1])) for c in centres])
    truth = np.repeat(np.arange(len(centres)), per_blob)
    return samples, truth


def _purity(labels, truth):
    """Fraction of samples whose class's majority true blob is their own."""
    total = 0
    for label in np.unique(labels):
        total += np.bincount(truth[labels == label]).max()
    return total / len(labels)


def test_a_class_holding_two_separated_blobs_is_split():
    samples, truth = _blobs([[-5.0, 0.0], [5.0, 0.0]], per_blob=200, spread=0.3)
    config = IsodataConfig(expected_classes=2, initial_classes=1, min_samples_per_class=10, max_iterations=20)
    result = isodata(samples, config)
    assert len(result.centres) == 2
    assert sum(step["splits"] for step in result.history) >= 1
    assert _purity(result.labels, truth) == 1.0
    np.testing.assert_allclose(sorted(result.centres[:, 0]), [-5.0, 5.0], atol=0.1)


def test_two_near_identical_centres_are_merged():
    samples, _ = _blobs([[0.0, 0.0, 0.0]], per_blob=400, spread=1.0)
    # Start with many centres on one Gaussian blob; with K = 1 nothing splits and the close centres merge.
    config = IsodataConfig(
        expected_classes=1, initial_classes=6, min_samples_per_class=5, merge_parameter=1.5, max_iterations=40
    )
    result = isodata(samples, config)
    assert sum(step["merges"] for step in result.history) >= 1
    assert len(result.centres) < 6


def test_merging_joins_the_two_closest_centres_into_their_weighted_mean():
    # Two 4-D blobs 0.05 apart (well inside one class radius, about 0.19) and one far away: only the close pair
    # is within the merge threshold of 1.5 mean sample-to-centre distances.
    near, other, far = [0.0] * 4, [0.05, 0.0, 0.0, 0.0], [10.0] * 4
    samples, _ = _blobs([near, other, far], per_blob=100, spread=0.1, seed=1)
    config = IsodataConfig(
        expected_classes=2, initial_classes=3, min_samples_per_class=5, merge_parameter=1.5, max_iterations=5
    )
    result = isodata(samples, config, initial_centres=[near, other, far])
    assert sum(step["merges"] for step in result.history) == 1
    assert len(result.centres) == 2
    np.testing.assert_allclose(sorted(result.centres[:, 0]), [0.025, 10.0], atol=0.03)


def test_classes_under_the_minimum_size_are_discarded():
    samples, _ = _blobs([[0.0, 0.0], [8.0, 8.0]], per_blob=300, spread=0.5)
    outliers = np.array([[40.0, -40.0], [40.5, -40.0], [40.0, -40.5]])  # 3 samples, far away
    data = np.concatenate([samples, outliers])
    config = IsodataConfig(expected_classes=3, min_samples_per_class=10, max_iterations=30, initial_classes=3)
    result = isodata(data, config)
    assert result.counts.min() >= 10
    assert len(result.labels) == len(data)
    assert not np.any(np.linalg.norm(result.centres - [40.0, -40.0], axis=1) < 5.0)


def test_recovers_well_separated_gaussian_clusters():
    rng = np.random.default_rng(3)
    true_centres = rng.uniform(-20, 20, size=(6, 5))
    samples, truth = _blobs(true_centres, per_blob=150, spread=0.5, seed=4)
    config = IsodataConfig(expected_classes=6, min_samples_per_class=20, max_iterations=100, initial_classes=2)
    result = isodata(samples, config)
    assert len(result.centres) == 6
    assert _purity(result.labels, truth) == 1.0
    for centre in true_centres:
        assert np.min(np.linalg.norm(result.centres - centre, axis=1)) < 0.3


def test_is_deterministic_for_a_fixed_seed():
    samples, _ = _blobs(np.random.default_rng(5).normal(size=(8, 4)) * 3, per_blob=80, spread=1.0)
    config = IsodataConfig(expected_classes=8, min_samples_per_class=5, seed=7)
    first, second = isodata(samples, config), isodata(samples, config)
    np.testing.assert_array_equal(first.labels, second.labels)
    np.testing.assert_array_equal(first.centres, second.centres)


def test_labels_are_the_nearest_returned_centre_and_centres_the_class_means():
    samples, _ = _blobs(np.random.default_rng(6).normal(size=(5, 3)) * 4, per_blob=100, spread=1.0)
    result = isodata(samples, IsodataConfig(expected_classes=5, min_samples_per_class=5))
    for label, centre in enumerate(result.centres):
        np.testing.assert_allclose(samples[result.labels == label].mean(axis=0), centre, atol=1e-9)
    assert np.all(np.bincount(result.labels) == result.counts)


def test_invalid_input_raises_a_typed_error():
    with pytest.raises(IsodataError, match="NaN"):
        isodata(np.array([[0.0, np.nan], [1.0, 1.0]]), IsodataConfig(min_samples_per_class=1))
    with pytest.raises(IsodataError, match="shape"):
        isodata(np.zeros(10))
    with pytest.raises(IsodataError, match="split_parameter"):
        isodata(np.zeros((10, 2)), IsodataConfig(split_parameter=0.0))
