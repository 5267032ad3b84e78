import numpy as np
import pytest
import torch

from speechface_training.decode import (
    DecodeError,
    Smoothing,
    decode_binary_codes,
    decode_patterns,
    interpolate_frames,
    smooth_frames,
)
from speechface_training.models import PaperNet, PaperNetConfig, bits_for_patterns, pattern_codes


def test_paper_net_maps_six_by_eighteen_windows_to_five_probabilities():
    net = PaperNet(PaperNetConfig())
    out = net(torch.randn(7, 6, 18))
    assert out.shape == (7, 5)
    assert torch.all((out > 0) & (out < 1))
    assert sum(p.numel() for p in net.parameters()) == 108 * 80 + 80 + 80 * 5 + 5


def test_twenty_nine_patterns_need_five_bits():
    assert bits_for_patterns(29) == 5
    assert bits_for_patterns(32) == 5
    assert bits_for_patterns(33) == 6
    assert bits_for_patterns(1) == 1


def test_pattern_codes_are_most_significant_bit_first_and_decode_back():
    indices = torch.tensor([0, 1, 6, 28])
    codes = pattern_codes(indices, 5)
    assert codes[2].tolist() == [0, 0, 1, 1, 0]
    assert decode_binary_codes(codes.numpy()).tolist() == [0, 1, 6, 28]


def test_bits_at_exactly_one_half_count_as_one():
    assert decode_binary_codes(np.array([[0.5, 0.4999, 0.5001]])).tolist() == [0b101]


def test_codes_beyond_the_pattern_book_clamp_to_the_last_pattern():
    centroids = np.array([[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]])  # (3 patterns, 2 FAPs)
    indices, values = decode_patterns(np.array([[1.0, 1.0], [0.0, 1.0]]), centroids)  # codes 3, 1
    assert indices.tolist() == [2, 1]
    np.testing.assert_allclose(values, [[4.0, 5.0], [2.0, 3.0]])


def test_moving_average_smoothing_repeats_edge_frames():
    values = np.array([[0.0], [3.0], [0.0], [6.0]])
    smoothed = smooth_frames(values, Smoothing(moving_average_frames=3))
    np.testing.assert_allclose(smoothed[:, 0], [1.0, 1.0, 3.0, 4.0], atol=1e-12)


def test_smoothing_of_one_frame_is_the_identity_and_even_widths_are_refused():
    values = np.random.default_rng(0).normal(size=(5, 2))
    np.testing.assert_allclose(smooth_frames(values, Smoothing(1)), values)
    with pytest.raises(DecodeError, match="odd"):
        Smoothing(moving_average_frames=2)


def test_smoothing_round_trips_through_the_sidecar_form():
    smoothing = Smoothing(moving_average_frames=5)
    assert Smoothing.from_json(smoothing.to_json()) == smoothing
    assert smoothing.lookahead_frames == 2


def test_interpolation_is_linear_between_frames_and_holds_the_edges():
    times = np.array([0.0, 0.1])
    values = np.array([[0.0, 10.0], [1.0, 20.0]])
    out = interpolate_frames(times, values, np.array([-1.0, 0.025, 0.05, 5.0]))
    np.testing.assert_allclose(out, [[0.0, 10.0], [0.25, 12.5], [0.5, 15.0], [1.0, 20.0]])
