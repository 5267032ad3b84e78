import numpy as np
import pytest
import torch

from speechface_training.dataset import ClipPairs, sequence_set
from speechface_training.models import DefaultNet, DefaultNetConfig
from speechface_training.runtime import assemble_windows


def _net(**kwargs) -> DefaultNet:
    torch.manual_seed(0)
    net = DefaultNet(DefaultNetConfig(feature_dimension=5, output_dimension=3, **kwargs)).eval()
    net.set_output_statistics(torch.tensor([1.0, -2.0, 3.0]), torch.tensor([10.0, 20.0, 30.0]))
    return net


def test_the_window_is_exactly_the_receptive_field_and_a_mismatch_is_refused():
    assert DefaultNetConfig().window_frames == DefaultNetConfig().receptive_field == 30
    with pytest.raises(ValueError, match="receptive field"):
        DefaultNet(DefaultNetConfig(past_frames=20, future_frames=2))


def test_outputs_depend_on_every_window_frame():
    net = _net()
    window = torch.randn(1, 30, 5, requires_grad=True)
    net(window).sum().backward()
    assert torch.all(window.grad.abs().sum(dim=2) > 0)


def test_sequence_mode_training_sees_exactly_the_runtime_windows():
    """What the net is trained on (whole padded clips) equals what the runtime feeds it (clamped windows)."""
    net = _net()
    rng = np.random.default_rng(0)
    frames = rng.normal(size=(40, 5)).astype(np.float32)  # (F, D)
    centres = np.array([-1, 3, 7, 19, 35, 39, 43])  # one phase mod 4 (as at 25 fps); beyond both ends (clamped)
    pairs = ClipPairs(
        name="clip",
        augmentation="clean",
        features=frames,
        window_index=np.zeros((7, 30), dtype=np.int64),
        centres=centres,
        targets=np.zeros((7, 3), dtype=np.float32),
        valid=np.ones(7, dtype=bool),
    )
    data = sequence_set([pairs], lambda x: x, past_frames=25, future_frames=4, stride=2)
    assert np.all(data.starts[0] % 2 == 0)
    with torch.no_grad():
        hidden = net.trunk(torch.from_numpy(data.sequences[0]).T[None])[0]  # (C, P)
        from_sequence = net.head(hidden[:, torch.from_numpy(data.starts[0] // 2)].T)  # (7, K)
        windows = assemble_windows(frames, centres, past_frames=25, future_frames=4)
        from_windows = net.forward_standardised(torch.from_numpy(windows))
    torch.testing.assert_close(from_sequence, from_windows, atol=1e-5, rtol=1e-5)


def test_outputs_come_out_in_fap_units():
    net = _net()
    window = torch.randn(4, 30, 5)
    with torch.no_grad():
        expected = net.forward_standardised(window) * torch.tensor([10.0, 20.0, 30.0]) + torch.tensor([1.0, -2.0, 3.0])
        torch.testing.assert_close(net(window), expected)


def test_centres_of_mixed_phase_cannot_train_a_strided_model():
    from speechface_training.dataset import DatasetError

    pairs = ClipPairs(
        name="clip",
        augmentation="clean",
        features=np.zeros((40, 5), dtype=np.float32),
        window_index=np.zeros((2, 30), dtype=np.int64),
        centres=np.array([3, 6]),
        targets=np.zeros((2, 3), dtype=np.float32),
        valid=np.ones(2, dtype=bool),
    )
    with pytest.raises(DatasetError, match="phases"):
        sequence_set([pairs], lambda x: x, past_frames=25, future_frames=4, stride=2)
