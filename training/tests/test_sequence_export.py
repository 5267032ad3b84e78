"""The sequence model (sequence_export.py, docs/contract.md "Sequence model") equals the batch model: on the golden
vectors the Python reference wrote, on the shipped models, and for every model `export` writes."""

import json
from pathlib import Path

import numpy as np
import onnxruntime
import pytest

from speechface_training import export
from speechface_training.golden import decode_array, shipped_sidecars
from speechface_training.sequence_export import (
    SEQUENCE_TOLERANCE,
    max_scaled_difference,
    max_sequence_batch_difference,
    sequence_from_windows,
)

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "fixtures" / "golden"
FIXTURES = ROOT / "tests" / "fixtures" / "models"
SIGNALS = ("speech", "silence", "white-noise", "sine-sweep", "clipped")


def run_sequence(path: Path, frames: np.ndarray) -> np.ndarray:
    """(L, D) frames → the sequence model's (P, K) outputs through Python onnxruntime."""
    session = onnxruntime.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    return session.run(["output"], {"features": frames[None].astype(np.float32)})[0][0]


@pytest.mark.parametrize("signal", SIGNALS)
def test_sequence_model_gives_the_golden_outputs_of_the_batch_model(signal):
    sidecar = json.loads((FIXTURES / "random-default.json").read_text())
    golden = json.loads((GOLDEN / f"model-default-{signal}.json").read_text())
    windows = decode_array(golden["windows"])  # (N, T, D), consecutive windows framesPerOutput frames apart
    step = sidecar["sequence"]["framesPerOutput"]
    frames = sequence_from_windows(windows, step)  # (T + step·(N − 1), D)
    np.testing.assert_array_equal(frames[step : step + windows.shape[1]], windows[1], "windows are not contiguous")
    outputs = run_sequence(FIXTURES / sidecar["sequence"]["modelFile"], frames)  # (N, K)
    expected = decode_array(golden["outputs"])  # (N, K)
    # The contract's tolerance for one network run two ways: float32 sums in another order.
    assert max_scaled_difference(outputs, expected) <= SEQUENCE_TOLERANCE


# Every shipped sidecar that names a sequence model (found in public/models, not named here) and the fixture's.
SEQUENCE_SIDECARS = [
    path.relative_to(ROOT).with_suffix("").as_posix()
    for path in shipped_sidecars()
    if "sequence" in json.loads(path.read_text())
] + ["tests/fixtures/models/random-default"]


def test_the_shipped_default_model_has_a_sequence_model():
    assert "public/models/default" in SEQUENCE_SIDECARS


@pytest.mark.parametrize("name", SEQUENCE_SIDECARS)
def test_committed_sequence_model_equals_its_batch_model(name):
    sidecar = json.loads((ROOT / f"{name}.json").read_text())
    folder = (ROOT / name).parent
    difference = max_sequence_batch_difference(
        folder / sidecar["modelFile"],
        folder / sidecar["sequence"]["modelFile"],
        window_frames=sidecar["input"]["shape"][1],
        feature_dimension=sidecar["featureDimension"],
        frames_per_output=sidecar["sequence"]["framesPerOutput"],
    )
    assert difference <= SEQUENCE_TOLERANCE


def test_export_writes_the_sequence_model_of_a_convolutional_network(tmp_path):
    model, description = export.random_fixture("default")
    _, json_path = export.export_model(model, description, tmp_path)
    sidecar = json.loads(json_path.read_text())
    assert sidecar["sequence"] == {"modelFile": "random-default.sequence.onnx", "framesPerOutput": 4}
    assert (tmp_path / "random-default.sequence.onnx").is_file()


def test_export_writes_no_sequence_model_for_the_paper_network(tmp_path):
    model, description = export.random_fixture("paper")
    _, json_path = export.export_model(model, description, tmp_path)
    assert "sequence" not in json.loads(json_path.read_text())
    assert sorted(path.name for path in tmp_path.iterdir()) == ["random-paper.json", "random-paper.onnx"]
