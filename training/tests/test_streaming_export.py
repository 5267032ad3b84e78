"""The streaming model (streaming_export.py, docs/contract.md "Streaming model") equals the batch model: on the golden
vectors the Python reference wrote, on the shipped models, and for every model `export` writes."""

import json
from pathlib import Path

import numpy as np
import onnxruntime
import pytest

from speechface_training import export
from speechface_training.golden import decode_array, shipped_sidecars
from speechface_training.sequence_export import max_scaled_difference, sequence_from_windows
from speechface_training.streaming_export import (
    STREAMING_TOLERANCE,
    max_streaming_batch_difference,
    run_streaming,
)

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "fixtures" / "golden"
FIXTURES = ROOT / "tests" / "fixtures" / "models"
SIGNALS = ("speech", "silence", "white-noise", "sine-sweep", "clipped")


@pytest.mark.parametrize("signal", SIGNALS)
def test_streaming_model_gives_the_golden_outputs_of_the_batch_model(signal):
    sidecar = json.loads((FIXTURES / "random-default.json").read_text())
    golden = json.loads((GOLDEN / f"model-default-{signal}.json").read_text())
    windows = decode_array(golden["windows"])  # (N, T, D), consecutive windows framesPerOutput frames apart
    streaming = sidecar["streaming"]
    frames = sequence_from_windows(windows, streaming["framesPerOutput"])  # (T + k·(N − 1), D)
    session = onnxruntime.InferenceSession(str(FIXTURES / streaming["modelFile"]), providers=["CPUExecutionProvider"])
    outputs = run_streaming(
        session,
        frames,
        window_frames=windows.shape[1],
        frames_per_output=streaming["framesPerOutput"],
        state_shape=tuple(streaming["stateShape"]),
    )  # (N, K)
    expected = decode_array(golden["outputs"])  # (N, K)
    assert max_scaled_difference(outputs, expected) <= STREAMING_TOLERANCE


def test_a_priming_call_gives_the_windows_of_a_whole_segment_last():
    # A stream's first call feeds a segment of 3 windows (T + 2k frames) with a zero state: its last 3 outputs are
    # those windows, through the batch model.
    sidecar = json.loads((FIXTURES / "random-default.json").read_text())
    frames = np.random.default_rng(5).standard_normal((38, sidecar["featureDimension"])).astype(np.float32)  # (38, D)
    windows = np.stack([frames[4 * p : 4 * p + 30] for p in range(3)])  # (3, 30, D)
    batch = onnxruntime.InferenceSession(str(FIXTURES / sidecar["modelFile"]), providers=["CPUExecutionProvider"])
    (expected,) = batch.run(["output"], {"features": windows})  # (3, K)
    streaming = onnxruntime.InferenceSession(
        str(FIXTURES / sidecar["streaming"]["modelFile"]), providers=["CPUExecutionProvider"]
    )
    state = np.zeros((1, *sidecar["streaming"]["stateShape"]), dtype=np.float32)
    outputs, next_state = streaming.run(["output", "next_state"], {"features": frames[None], "state": state})
    assert outputs.shape == (1, 10, expected.shape[1])  # ceil(19 positions / 2)
    assert next_state.shape == state.shape
    np.testing.assert_allclose(outputs[0, -3:], expected, rtol=1e-4, atol=1e-4)
    assert not np.allclose(outputs[0, 0], expected[0], rtol=1e-2, atol=1e-2)  # the first reads the zero state


# Every shipped sidecar that names a streaming model (found in public/models, not named here) and the fixture's.
STREAMING_SIDECARS = [
    path.relative_to(ROOT).with_suffix("").as_posix()
    for path in shipped_sidecars()
    if "streaming" in json.loads(path.read_text())
] + ["tests/fixtures/models/random-default"]


def test_the_shipped_live_and_playback_models_have_a_streaming_model():
    assert {"public/models/live", "public/models/playback"} <= set(STREAMING_SIDECARS)


@pytest.mark.parametrize("name", STREAMING_SIDECARS)
def test_committed_streaming_model_equals_its_batch_model(name):
    sidecar = json.loads((ROOT / f"{name}.json").read_text())
    folder = (ROOT / name).parent
    difference = max_streaming_batch_difference(
        folder / sidecar["modelFile"],
        folder / sidecar["streaming"]["modelFile"],
        window_frames=sidecar["input"]["shape"][1],
        feature_dimension=sidecar["featureDimension"],
        frames_per_output=sidecar["streaming"]["framesPerOutput"],
        state_shape=tuple(sidecar["streaming"]["stateShape"]),
    )
    assert difference <= STREAMING_TOLERANCE


def test_export_writes_the_streaming_model_of_a_convolutional_network(tmp_path):
    model, description = export.random_fixture("default")
    _, json_path = export.export_model(model, description, tmp_path)
    sidecar = json.loads(json_path.read_text())
    assert sidecar["streaming"] == {
        "modelFile": "random-default.streaming.onnx",
        "framesPerOutput": 4,
        "stateShape": [14, 64],
    }
    assert (tmp_path / "random-default.streaming.onnx").is_file()
