"""The shipped models' goldens (tests/fixtures/golden/shipped-*.json, written by the `golden` command) cover every
model sidecar in public/models, found in the folder, and are what the reference runtime computes now."""

import json
from pathlib import Path

import numpy as np
import pytest

from speechface_training.golden import (
    SHIPPED_GOLDEN_PREFIX,
    SHIPPED_GOLDEN_SIGNALS,
    compute_shipped_golden,
    decode_array,
    shipped_golden_file_name,
    shipped_sidecars,
    write_shipped_goldens,
)

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "fixtures" / "golden"
REGENERATE = "stale: run `training/.venv/bin/python -m speechface_training golden --out tests/fixtures/golden`"
COMMITTED = sorted(path.name for path in GOLDEN.glob(f"{SHIPPED_GOLDEN_PREFIX}*.json"))


def test_every_shipped_model_has_a_golden_per_signal_and_no_other_model_has_one():
    shipped = shipped_sidecars()
    assert {"default.json", "paper.json"} <= {path.name for path in shipped}
    expected = {shipped_golden_file_name(path.stem, signal) for path in shipped for signal in SHIPPED_GOLDEN_SIGNALS}
    assert set(COMMITTED) == expected, REGENERATE


@pytest.mark.parametrize("name", COMMITTED)
def test_committed_shipped_golden_matches_the_reference_runtime(name):
    committed = json.loads((GOLDEN / name).read_text())
    fresh = compute_shipped_golden(ROOT / committed["modelPath"], committed["signal"], golden_dir=GOLDEN)
    assert fresh["outputFrameCount"] == committed["outputFrameCount"] > 0, REGENERATE
    assert fresh["fapIds"] == committed["fapIds"], REGENERATE
    for key in ("times", "outputs", "faps"):
        np.testing.assert_allclose(
            decode_array(fresh[key]), decode_array(committed[key]), rtol=1e-5, atol=1e-4, err_msg=REGENERATE
        )


def test_writing_the_shipped_goldens_follows_the_folder(tmp_path):
    models = tmp_path / "models"
    models.mkdir()
    sidecar = json.loads((ROOT / "public/models/paper.json").read_text())
    (models / "other.json").write_text(json.dumps({**sidecar, "name": "other", "modelFile": "other.onnx"}))
    (models / "other.onnx").write_bytes((ROOT / "public/models" / sidecar["modelFile"]).read_bytes())
    (models / "notes.json").write_text('{"not": "a model"}')
    out = tmp_path / "golden"
    out.mkdir()
    for feature in GOLDEN.glob("features-paper-*.json"):
        (out / feature.name).write_bytes(feature.read_bytes())
    (out / shipped_golden_file_name("gone", "speech")).write_text("{}")  # a model that no longer ships
    written = write_shipped_goldens(out, models_dir=models)
    assert sorted(path.name for path in written) == ["shipped-other-silence.json", "shipped-other-speech.json"]
    assert sorted(path.name for path in out.glob(f"{SHIPPED_GOLDEN_PREFIX}*.json")) == sorted(
        path.name for path in written
    )
    assert json.loads(written[1].read_text())["modelPath"].endswith("models/other.json")
