import json
import shutil
from pathlib import Path

import pytest

from speechface_training.export import ExportError, metrics_from_evaluation, write_model_card

FIXTURES = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "models"


def _row(name: str, kind: str, error: float) -> dict:
    scores = {"clips": 3, "frames": 225, "error_square": error, "rms_frame_error_fap": 100 * error,
              "mouth_opening_r": {"mean": 0.5, "median": 0.5, "clips": 3}, "mouth_width_r": None,
              "pattern_accuracy": None, "offset_ms": 0.0, "rmse_per_fap": {"3": 10.0}}  # fmt: skip
    return {"name": name, "kind": kind, "splits": {"test": scores}}


EVALUATION = {
    "data": {"name": "GRID s1"},
    "evalFaps": [3],
    "predictors": [_row("mean face", "baseline", 0.8), _row("random-default", "model", 0.6), _row("p", "model", 0.7)],
}


def test_the_sidecar_gets_this_models_test_figures_and_the_baselines():
    metrics = metrics_from_evaluation(EVALUATION, "random-default")
    assert metrics["split"] == "test"
    assert metrics["model"]["error_square"] == 0.6
    assert metrics["baselines"]["mean face"]["error_square"] == 0.8
    assert list(metrics["otherModels"]) == ["p"]
    with pytest.raises(ExportError, match="no predictor 'absent'"):
        metrics_from_evaluation(EVALUATION, "absent")


def test_the_model_card_credits_grid_and_shows_the_figures(tmp_path):
    for suffix in (".onnx", ".json"):
        shutil.copy(FIXTURES / f"random-default{suffix}", tmp_path / f"random-default{suffix}")
    sidecar_path = tmp_path / "random-default.json"
    sidecar = json.loads(sidecar_path.read_text())
    sidecar["metrics"] = metrics_from_evaluation(EVALUATION, "random-default")
    sidecar_path.write_text(json.dumps(sidecar))
    card = write_model_card(sidecar_path, limits=["one speaker"]).read_text()
    assert "GRID corpus, Cooke et al. 2006, CC BY 4.0" in card
    assert "| **random-default** (this model) | 0.6000 | 60.0 | 0.500 | n/a |" in card
    assert "| mean face (baseline) | 0.8000 |" in card
    assert "- one speaker" in card
