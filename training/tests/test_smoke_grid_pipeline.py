"""End-to-end smoke run on a few real GRID s1 clips from the development copy at ../shared/data/grid-s1 (relative
to the repository root): prepare → cluster → train (both presets, briefly) → export → evaluate, asserting that the
trained default model beats the mean-face baseline on test clips it never trained on. Skips when the data is absent.
"""

import csv
import json
from pathlib import Path

import pytest

from speechface_training.cli import main

GRID = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "grid-s1"
TRAIN_CLIPS, VAL_CLIPS, TEST_CLIPS = 16, 2, 3


def _chosen_clips() -> dict[str, str]:
    with open(GRID / "split.tsv", encoding="utf-8") as table:
        rows = list(csv.DictReader(table, delimiter="\t"))
    wanted = {"train": TRAIN_CLIPS, "val": VAL_CLIPS, "test": TEST_CLIPS}
    chosen: dict[str, str] = {}
    for row in rows:
        if wanted.get(row["split"], 0) > 0:
            chosen[row["clip"]] = row["split"]
            wanted[row["split"]] -= 1
    return chosen


@pytest.mark.skipif(not (GRID / "split.tsv").is_file(), reason=f"GRID s1 development copy not found at {GRID}")
def test_smoke_grid_pipeline_trains_a_model_that_beats_the_mean_face_on_unseen_grid_clips(tmp_path):
    videos = tmp_path / "videos"
    videos.mkdir()
    clips = _chosen_clips()
    for name in clips:
        (videos / f"{name}.mp4").symlink_to(GRID / "clips" / f"{name}.mp4")
    (videos / "split.tsv").write_text(
        "clip\tsplit\n" + "".join(f"{name}\t{split}\n" for name, split in clips.items()), encoding="utf-8"
    )
    prepared, reports, models = tmp_path / "prepared", tmp_path / "reports", tmp_path / "models"

    assert main(["prepare", "--videos", str(videos), "--out", str(prepared), "--workers", "2", "--no-progress"]) == 0
    assert main(["cluster", "--prepared", str(prepared), "--out", str(reports), "--min-samples", "5",
                 "--split-parameters", "0.75", "--merge-parameters", "1.25", "--expected-classes", "16",
                 "--sample-frames", "1000"]) == 0  # fmt: skip
    (book,) = reports.glob("patterns*.json")
    for preset in ("default", "paper"):
        run = tmp_path / f"run-{preset}"
        assert main(["train", "--preset", preset, "--prepared", str(prepared), "--out", str(run), "--patterns",
                     str(book), "--epochs", "40" if preset == "default" else "15", "--augmented-copies", "1",
                     "--cache", str(tmp_path / "cache")]) == 0  # fmt: skip
        assert (run / "loss.png").stat().st_size > 0
        assert main(["export", "--run", str(run), "--out", str(models), "--name", preset]) == 0
        assert (models / f"{preset}.onnx").stat().st_size < 1024 * 1024
    assert main(["evaluate", "--model", str(models / "default.json"), "--model", str(models / "paper.json"),
                 "--prepared", str(prepared), "--out", str(reports), "--splits", "test",
                 "--patterns", str(book)]) == 0  # fmt: skip

    evaluation = json.loads((reports / "evaluation.json").read_text())
    scores = {p["name"]: p["splits"]["test"] for p in evaluation["predictors"]}
    assert scores["default"]["clips"] == TEST_CLIPS
    assert scores["paper"]["clips"] == TEST_CLIPS
    assert scores["default"]["error_square"] < scores["mean face"]["error_square"], scores

    from speechface_training.robustness import CONDITIONS, robustness

    table = robustness(prepared, [models / "default.json"], evaluation["evalFaps"], max_clips=2)["errorSquare"]
    assert list(table) == list(CONDITIONS)
    assert all(0 < scores["default"] < 2 for scores in table.values())
