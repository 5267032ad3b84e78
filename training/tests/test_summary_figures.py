"""The summary figures at the end of `train` and `evaluate`: written beside the report, valid PNGs of the stated size.

Data: the synthetic prepared dataset of synthetic_prepared.py (clips of 3 s with audio) and the random-weight
fixture models of tests/fixtures/models; no development copy.
"""

import json
import struct
from pathlib import Path

from synthetic_prepared import write_synthetic_prepared

from speechface_training.cli import main
from speechface_training.summary_figures import (
    DPI,
    EVALUATION_FIGURE_SIZE_IN,
    TRAIN_FIGURE_SIZE_IN,
    write_evaluation_summary,
)

FIXTURE_MODELS = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "models"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) in pixels from the IHDR chunk, after checking the PNG signature."""
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, f"{path} is not a PNG"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def expected_pixels(size_in: tuple[float, float]) -> tuple[int, int]:
    return round(size_in[0] * DPI), round(size_in[1] * DPI)


def test_train_writes_a_summary_png_of_the_stated_size_beside_run_json(tmp_path):
    prepared, run = tmp_path / "prepared", tmp_path / "run"
    write_synthetic_prepared(prepared, with_audio=True, splits=("train", "train", "train", "train", "val", "val"))
    argv = ["train", "--preset", "default", "--prepared", str(prepared), "--out", str(run)]
    assert main([*argv, "--epochs", "2", "--augmented-copies", "0", "--cache", str(tmp_path / "cache")]) == 0
    assert (run / "run.json").is_file()
    assert png_size(run / "summary.png") == expected_pixels(TRAIN_FIGURE_SIZE_IN)


def test_evaluate_writes_a_summary_png_of_the_stated_size_beside_its_report(tmp_path):
    prepared, out = tmp_path / "prepared", tmp_path / "report"
    write_synthetic_prepared(prepared, clips=4, splits=("train", "train", "test", "test"), with_audio=True)
    argv = ["evaluate", "--prepared", str(prepared), "--out", str(out), "--stem", "eval"]
    assert main([*argv, "--model", str(FIXTURE_MODELS / "random-default.json")]) == 0
    assert (out / "eval.json").is_file()
    assert png_size(out / "eval-summary.png") == expected_pixels(EVALUATION_FIGURE_SIZE_IN)


def test_the_evaluation_summary_adds_the_closure_auc_when_the_report_has_a_closure_table(tmp_path):
    metrics = {
        "rmse_per_fap": {"3": 40.0, "4": 30.0},
        "mouth_opening_r": {"mean": 0.8, "median": 0.8, "clips": 2},
        "mouth_width_r": {"mean": None, "median": None, "clips": 0},
    }
    predictor = {"name": "default model", "splits": {"train": metrics, "test": metrics}}
    closure = {"default model": {"kal": {"closure_auc": 0.91}}, "energy envelope": {"kal": {"closure_auc": 0.55}}}
    report = {"data": {"name": "synthetic", "closure": closure}, "evalFaps": [3, 4], "predictors": [predictor]}
    (tmp_path / "evaluation.json").write_text(json.dumps(report))
    without = {**report, "data": {"name": "synthetic"}}
    (tmp_path / "plain.json").write_text(json.dumps(without))
    with_closure = write_evaluation_summary(tmp_path / "evaluation.json", tmp_path / "with.png")
    plain = write_evaluation_summary(tmp_path / "plain.json", tmp_path / "plain.png")
    assert png_size(with_closure) == png_size(plain) == expected_pixels(EVALUATION_FIGURE_SIZE_IN)
    assert with_closure.read_bytes() != plain.read_bytes()  # the third panel is drawn
