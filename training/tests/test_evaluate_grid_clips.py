"""`evaluate --videos` end to end on four real GRID s1 clips, preparing them itself (needs the GRID s1 dev copy)."""

import json
import shutil
from pathlib import Path

import pytest

from speechface_training.cli import main

GRID = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "grid-s1"
CLIPS = {"bbaf2n": "train", "bbaf4p": "train", "bbaf3s": "test", "bbal6n": "test"}
FIXTURE_MODELS = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "models"

pytestmark = pytest.mark.skipif(
    not all((GRID / "clips" / f"{name}.mp4").is_file() for name in CLIPS),
    reason=f"needs the GRID s1 development copy at {GRID}",
)


def test_evaluate_prepares_a_folder_of_videos_and_scores_the_baselines_and_a_model(tmp_path):
    videos = tmp_path / "videos"
    videos.mkdir()
    for name in CLIPS:
        shutil.copy(GRID / "clips" / f"{name}.mp4", videos / f"{name}.mp4")
    split = tmp_path / "split.tsv"
    split.write_text("clip\tsplit\n" + "".join(f"{name}\t{s}\n" for name, s in CLIPS.items()))
    out = tmp_path / "report"
    argv = ["evaluate", "--videos", str(videos), "--split-file", str(split), "--out", str(out)]
    assert main([*argv, "--model", str(FIXTURE_MODELS / "random-default.json")]) == 0
    assert (out / "prepared" / "manifest.json").is_file()
    report = json.loads((out / "evaluation.json").read_text())
    by_name = {predictor["name"]: predictor for predictor in report["predictors"]}
    assert set(by_name) == {"mean face", "energy jaw", "random-default"}
    test = {name: predictor["splits"]["test"] for name, predictor in by_name.items()}
    assert all(metrics["clips"] == 2 for metrics in test.values())
    # Real speech opens the mouth when it is loud: the energy jaw tracks mouth opening on unseen clips.
    assert test["energy jaw"]["mouth_opening_r"]["mean"] > 0.3
    assert (out / "fig6.png").stat().st_size > 0
