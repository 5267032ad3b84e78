"""The TypeScript suites' committed fixtures (tiny models, the energy→jaw model, the 44.1 kHz clip, the CLI reference
tracks) are what scripts/make-test-fixtures.py writes now, and each committed .onnx gives its committed outputs.
ONNX bytes may differ between torch versions, so models are compared by what they compute, not byte for byte."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import onnxruntime
import pytest
import soundfile

from speechface_training.features.config import PRESET_NAMES
from speechface_training.sidecar import Sidecar, preset_mismatches, read_sidecar

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "tests" / "fixtures"
SCRIPT = ROOT / "scripts" / "make-test-fixtures.py"
REGENERATE = "stale: run `training/.venv/bin/python scripts/make-test-fixtures.py`"
TINY_MODELS = ("tiny-direct", "tiny-pattern")


@pytest.fixture(scope="module")
def fresh(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("fixtures")
    subprocess.run([sys.executable, "-W", "ignore", str(SCRIPT), "--out", str(out)], check=True, capture_output=True)
    return out


def read_json(path: Path):
    return json.loads(path.read_text())


# Every committed sidecar that names a preset (default, paper), shipped or fixture; "test" and "default-global" do not.
PRESET_SIDECARS = sorted(
    path
    for path in [*(ROOT / "public" / "models").glob("*.json"), *(FIXTURES / "models").glob("*.json")]
    if read_json(path).get("preset") in PRESET_NAMES
)


@pytest.mark.parametrize("path", PRESET_SIDECARS, ids=lambda path: f"{path.parent.name}/{path.name}")
def test_every_committed_sidecar_that_names_a_preset_agrees_with_it(path):
    assert preset_mismatches(read_sidecar(path)) == []


def test_the_energy_jaw_sidecar_names_no_preset_because_its_global_normalisation_contradicts_the_default_one():
    sidecar = read_json(FIXTURES / "models" / "energy-jaw.json")
    assert sidecar["preset"] == sidecar["features"]["preset"] == "default-global"
    sidecar["preset"] = sidecar["features"]["preset"] = "default"
    assert preset_mismatches(Sidecar.from_json(sidecar)) == [
        "its features differ from preset 'default' in ['normalization']"
    ]


def run_onnx(path: Path, features: np.ndarray) -> np.ndarray:
    """(B, T, D) float32 → the model's (B, K) output through Python onnxruntime."""
    session = onnxruntime.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    return session.run(["output"], {"features": features.astype(np.float32)})[0]


@pytest.mark.parametrize("name", [*TINY_MODELS, "energy-jaw"])
def test_committed_sidecars_are_what_the_script_writes(fresh, name):
    assert read_json(FIXTURES / "models" / f"{name}.json") == read_json(fresh / "models" / f"{name}.json"), REGENERATE


@pytest.mark.parametrize("name", TINY_MODELS)
def test_committed_tiny_model_gives_its_committed_outputs_and_the_fresh_ones(fresh, name):
    committed = read_json(FIXTURES / "models" / f"{name}-io.json")
    regenerated = read_json(fresh / "models" / f"{name}-io.json")
    assert committed["batch"] == regenerated["batch"] == 5
    np.testing.assert_array_equal(committed["inputs"], regenerated["inputs"], err_msg=REGENERATE)
    np.testing.assert_allclose(committed["outputs"], regenerated["outputs"], rtol=1e-5, atol=1e-6, err_msg=REGENERATE)
    inputs = np.asarray(committed["inputs"], dtype=np.float32).reshape(committed["batch"], 6, 4)  # (B, T, D)
    outputs = run_onnx(FIXTURES / "models" / f"{name}.onnx", inputs).reshape(-1)  # (B·K,)
    np.testing.assert_allclose(outputs, committed["outputs"], rtol=1e-5, atol=1e-6, err_msg=REGENERATE)


def test_committed_energy_jaw_model_computes_what_the_fresh_one_does(fresh):
    sidecar = read_json(FIXTURES / "models" / "energy-jaw.json")
    features = np.random.default_rng(3).standard_normal((64, *sidecar["input"]["shape"][1:]))  # (B, T, D)
    # The centre frame's energy from −80 to −10 dBFS, normalised as the sidecar says: closed to wide open.
    energy = sidecar["featureNames"].index("energy")
    mean, std = sidecar["normalization"]["mean"][energy], sidecar["normalization"]["std"][energy]
    features[:, sidecar["context"]["pastFrames"], energy] = (np.linspace(-80.0, -10.0, 64) - mean) / std
    committed = run_onnx(FIXTURES / "models" / "energy-jaw.onnx", features)  # (B, K)
    regenerated = run_onnx(fresh / "models" / "energy-jaw.onnx", features)
    np.testing.assert_allclose(committed, regenerated, rtol=1e-5, atol=1e-4, err_msg=REGENERATE)
    jaw = committed[:, sidecar["output"]["faps"].index(3)]
    assert jaw.min() < 50 and jaw.max() > 350, "the energy→jaw model should span closed to open on these inputs"


def test_committed_44k_clip_is_what_the_script_writes(fresh):
    name = "grid-s1-bbaf3s-44k-stereo-24bit.wav"
    committed, committed_rate = soundfile.read(str(FIXTURES / "audio" / name), dtype="int32")  # (N, 2)
    regenerated, regenerated_rate = soundfile.read(str(fresh / "audio" / name), dtype="int32")
    assert committed_rate == regenerated_rate == 44100
    assert committed.shape == regenerated.shape and committed.shape[1] == 2, REGENERATE
    # int32-scaled 24-bit samples: one 24-bit step is 256.
    assert np.max(np.abs(committed.astype(np.int64) - regenerated)) <= 256, REGENERATE


def test_committed_cli_reference_tracks_are_what_the_reference_runtime_computes(fresh):
    committed = read_json(FIXTURES / "golden" / "cli-reference.json")
    regenerated = read_json(fresh / "golden" / "cli-reference.json")
    assert [(case["model"], case["input"]) for case in committed["cases"]] == [
        (case["model"], case["input"]) for case in regenerated["cases"]
    ], REGENERATE
    for old, new in zip(committed["cases"], regenerated["cases"], strict=True):
        where = f"{old['model']} on {old['input']}: {REGENERATE}"
        assert old["faps"] == new["faps"], where
        np.testing.assert_allclose(old["times"], new["times"], atol=1e-9, err_msg=where)
        # The golden rounds to 1e-6; float32 inference repeats to ~1e-5 relative on FAPs of up to ~2600 units.
        np.testing.assert_allclose(old["values"], new["values"], rtol=1e-5, atol=1e-5, err_msg=where)
