import numpy as np
import pytest

from speechface_training.dataset import DatasetError, PairSet, SequenceSet
from speechface_training.features import preset_config
from speechface_training.train import TrainConfig, future_frames_for_budget, split_clips, train_default, train_paper


def test_the_default_look_ahead_budget_allows_four_future_frames():
    features = preset_config("default").to_dict()
    future = future_frames_for_budget(features, 0.0, 0.060)
    assert future == 4  # 4·10 ms + 12.5 ms = 52.5 ms ≤ 60 ms; 5 would be 62.5 ms
    with pytest.raises(DatasetError, match="budget"):
        future_frames_for_budget(features, 0.0, 0.010)


def test_clips_without_a_split_get_a_fixed_hash_split():
    manifest = {"clips": [{"name": f"clip{i}", "split": None} for i in range(100)]}
    train, val = split_clips(manifest, None)
    assert len(train) + len(val) == 100 and 3 <= len(val) <= 20
    assert split_clips(manifest, None) == (train, val)
    assert not {c["name"] for c in train} & {c["name"] for c in val}


def _synthetic_sequences(clips: int, rng: np.random.Generator) -> SequenceSet:
    """FAP k at output frame n = 50·feature k of the window's centre frame (frame start + 25)."""
    sequences, starts, targets = [], [], []
    for _ in range(clips):
        frames = rng.standard_normal((140, 4)).astype(np.float32)
        start = np.arange(0, 100, 4)
        sequences.append(frames)
        starts.append(start)
        targets.append(50 * frames[start + 25, :2])
    return SequenceSet(sequences=sequences, starts=starts, targets=targets)


def test_default_training_learns_a_function_of_the_window():
    rng = np.random.default_rng(0)
    config = TrainConfig(preset="default", max_epochs=15, learning_rate=5e-3, extra={"output_faps": [3, 4]})
    model, history, metrics = train_default(config, _synthetic_sequences(32, rng), _synthetic_sequences(8, rng),
                                            past_frames=25, future_frames=4)  # fmt: skip
    assert history[-1]["train_loss"] < history[0]["train_loss"]
    assert metrics["val_rmse_fap"] < 0.5 * metrics["val_rmse_fap_mean_face"]


def test_paper_training_learns_the_pattern_code_of_a_learnable_mapping():
    rng = np.random.default_rng(1)
    centroids = np.array([[0.0], [100.0], [200.0], [300.0]])  # 4 patterns, 2 bits
    frames = rng.standard_normal((2000, 18)).astype(np.float32)
    index = np.clip(np.arange(2000)[:, None] + np.arange(-3, 3)[None, :], 0, 1999)  # (N, 6)
    labels = (frames[:, 0] > 0).astype(int) * 2 + (frames[:, 1] > 0).astype(int)  # pattern of the centre frame
    targets = centroids[labels].astype(np.float32)

    def pair_set(rows: slice) -> PairSet:
        return PairSet(features=frames, window_index=index[rows], targets=targets[rows],
                       clip_of_row=np.zeros(len(targets[rows]), dtype=np.int64), clip_names=["x"])  # fmt: skip

    # the window's 4th frame (index 3) is the centre frame: targets follow frame n, windows n−3 … n+2
    config = TrainConfig(preset="paper", max_epochs=12, learning_rate=0.01)  # 10x the paper's, to be quick
    _, history, metrics = train_paper(config, pair_set(slice(0, 1600)), pair_set(slice(1600, 2000)), centroids, None)
    assert history[-1]["val_loss"] < 0.9 * history[0]["val_loss"]
    assert metrics["val_pattern_accuracy"] > 0.5  # chance is 0.25
