"""An interrupted `train` (and its feature cache) resumes without a corrupt cache and ends as a clean run does.

Data: the synthetic prepared dataset of synthetic_prepared.py (6 clips of 3 s with audio), no development copy.
Interruptions are simulated the two ways a real one leaves its traces: a writer stopped halfway (KeyboardInterrupt
raised after part of the bytes are written) and files left broken on disk (a truncated cache entry, a leftover
temporary file).
"""

import json

import numpy as np
import pytest
import torch
from synthetic_prepared import write_synthetic_prepared

from speechface_training.atomic import atomic_writer, write_json_atomic
from speechface_training.dataset import FeatureCache
from speechface_training.train import TrainConfig, train


def _config() -> TrainConfig:
    return TrainConfig(preset="default", max_epochs=2, augmented_copies=0, batch_size=4)


def _weights(run_dir) -> dict[str, np.ndarray]:
    return {key: value.numpy() for key, value in torch.load(run_dir / "checkpoint.pt", weights_only=True).items()}


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    root = tmp_path_factory.mktemp("clean")
    splits = ("train", "train", "train", "train", "val", "val")
    write_synthetic_prepared(root / "prepared", with_audio=True, splits=splits)
    run = train(_config(), root / "prepared", root / "run", cache_dir=root / "cache")
    return root, run


def _assert_same_as_clean(run: dict, run_dir, clean_root, clean_run: dict) -> None:
    assert run["metrics"] == clean_run["metrics"]
    assert run["history"] == clean_run["history"]  # the same losses, epoch by epoch
    assert run["normalization"] == clean_run["normalization"]
    weights, clean_weights = _weights(run_dir), _weights(clean_root / "run")
    for key, value in clean_weights.items():
        np.testing.assert_array_equal(weights[key], value, err_msg=key)
    assert json.loads((run_dir / "run.json").read_text())["metrics"] == clean_run["metrics"]
    assert not list(run_dir.parent.rglob("*.partial")), "no temporary file is left behind"


def test_a_truncated_cache_entry_and_a_leftover_temporary_file_are_recomputed_not_trusted(clean, tmp_path):
    clean_root, clean_run = clean
    cache = tmp_path / "cache"
    entries_dir = next((clean_root / "cache" / "features").iterdir())
    target = cache / "features" / entries_dir.name
    target.mkdir(parents=True)
    entries = sorted(entries_dir.glob("*.npy"))
    for entry in entries:
        (target / entry.name).write_bytes(entry.read_bytes())
    broken = target / entries[0].name
    broken.write_bytes(broken.read_bytes()[:100])  # header and a few values: np.load cannot make the array
    (target / f".{entries[1].name}.k3j2.partial").write_bytes(b"\x93NUMPY half")

    run = train(_config(), clean_root / "prepared", tmp_path / "run", cache_dir=cache)
    _assert_same_as_clean(run, tmp_path / "run", clean_root, clean_run)
    np.testing.assert_array_equal(np.load(broken), np.load(entries_dir / entries[0].name))


def test_a_train_run_killed_while_writing_its_checkpoint_resumes_to_the_clean_result(clean, tmp_path, monkeypatch):
    clean_root, clean_run = clean
    real_save = torch.save

    def killed_halfway(obj, handle, *args, **kwargs):
        real_save(obj, handle, *args, **kwargs)
        handle.seek(handle.tell() // 2)
        handle.truncate()
        raise KeyboardInterrupt

    monkeypatch.setattr(torch, "save", killed_halfway)
    with pytest.raises(KeyboardInterrupt):
        train(_config(), clean_root / "prepared", tmp_path / "run", cache_dir=tmp_path / "cache")
    assert not (tmp_path / "run" / "checkpoint.pt").exists() and not (tmp_path / "run" / "run.json").exists()
    monkeypatch.setattr(torch, "save", real_save)

    run = train(_config(), clean_root / "prepared", tmp_path / "run", cache_dir=tmp_path / "cache")
    _assert_same_as_clean(run, tmp_path / "run", clean_root, clean_run)


def test_a_cache_entry_whose_write_is_interrupted_is_absent_and_computed_on_the_next_run(tmp_path, monkeypatch):
    cache = FeatureCache(tmp_path, {"preset": "x"})
    features = np.arange(12, dtype=np.float32).reshape(6, 2)
    real_save = np.save

    def killed_halfway(handle, array, *args, **kwargs):
        real_save(handle, array, *args, **kwargs)
        handle.seek(handle.tell() // 2)
        handle.truncate()
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "save", killed_halfway)
    with pytest.raises(KeyboardInterrupt):
        cache.get("clip", "clean", lambda: features)
    monkeypatch.setattr(np, "save", real_save)
    assert list(cache.directory.iterdir()) == [cache.directory / "config.json"]  # no entry, no temporary file

    calls = []
    again = FeatureCache(tmp_path, {"preset": "x"})
    result = again.get("clip", "clean", lambda: calls.append(1) or features)
    np.testing.assert_array_equal(result, features)
    assert calls == [1] and again.get("clip", "clean", lambda: calls.append(1) or features) is not None
    assert calls == [1]  # now cached


def test_an_atomic_write_that_fails_leaves_the_previous_file_whole(tmp_path):
    path = tmp_path / "record.json"
    write_json_atomic(path, {"version": 1})
    with pytest.raises(RuntimeError, match="disk full"):
        with atomic_writer(path) as handle:
            handle.write(b'{"version": 2, "half')
            raise RuntimeError("disk full")
    assert json.loads(path.read_text()) == {"version": 1}
    assert [p.name for p in tmp_path.iterdir()] == ["record.json"]
