"""The committed model goldens (tests/fixtures/golden/model-*.json) are what the reference runtime computes now."""

import json
from pathlib import Path

import numpy as np
import pytest

from speechface_training.export import compute_model_golden
from speechface_training.golden import decode_array

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "fixtures" / "golden"
MODELS = ROOT / "tests" / "fixtures" / "models"
REGENERATE = (
    "stale: run `training/.venv/bin/python -m speechface_training export --model-goldens tests/fixtures/golden`"
)


@pytest.mark.parametrize("name", ["model-paper-speech.json", "model-default-speech.json", "model-default-silence.json"])
def test_committed_model_goldens_match_the_reference_runtime(name):
    committed = json.loads((GOLDEN / name).read_text())
    preset = committed["preset"]
    fresh = compute_model_golden(MODELS / f"random-{preset}.json", GOLDEN / committed["featureGolden"])
    assert fresh["outputFrameCount"] == committed["outputFrameCount"] > 0, REGENERATE
    assert fresh["centreFrames"] == committed["centreFrames"], REGENERATE
    for key in ("windows", "outputs", "faps"):
        np.testing.assert_allclose(
            decode_array(fresh[key]), decode_array(committed[key]), rtol=1e-5, atol=1e-5, err_msg=REGENERATE
        )
    if preset == "paper":
        assert fresh["patternIndices"] == committed["patternIndices"], REGENERATE


def test_model_goldens_state_shapes_that_fit_their_model():
    committed = json.loads((GOLDEN / "model-default-speech.json").read_text())
    sidecar = json.loads((MODELS / "random-default.json").read_text())
    frames = committed["outputFrameCount"]
    assert committed["windows"]["shape"] == [frames, *sidecar["input"]["shape"][1:]]
    assert committed["faps"]["shape"] == [frames, len(sidecar["output"]["faps"])]
    assert frames == int(np.ceil(committed["sampleCount"] / committed["sampleRateHz"] * 25 - 1e-9))
