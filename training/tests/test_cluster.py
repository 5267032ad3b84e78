import json

import numpy as np
import pytest
from synthetic_prepared import FAP_IDS, SHAPES, write_synthetic_prepared

from speechface_training.cli import main
from speechface_training.cluster import (
    ClusterError,
    SweepConfig,
    choose_row,
    default_cluster_faps,
    read_pattern_book,
)


def test_default_cluster_faps_leave_out_the_rotations():
    assert default_cluster_faps([3, 4, 23, 31, 48, 49, 50, 51]) == [3, 4, 31, 51]


def _row(classes, error):
    return {"classes": classes, "error_square": error, "min_samples_per_class": 0}


def test_the_choice_rule_picks_the_papers_29_patterns_on_the_papers_own_table_1():
    # The paper's Table 1: classes and error square for min samples 32, 20, 10, 5, 3.
    rows = [_row(18, 3.559787), _row(21, 4.813459), _row(23, 2.947106), _row(29, 2.916784), _row(33, 2.997993)]
    assert choose_row(rows, SweepConfig())["classes"] == 29


def test_the_choice_never_takes_more_patterns_than_five_bits_code():
    rows = [_row(23, 0.30), _row(29, 0.29), _row(33, 0.10)]
    assert choose_row(rows, SweepConfig())["classes"] == 29


def test_choosing_refuses_when_every_row_needs_more_than_five_bits():
    with pytest.raises(ClusterError, match="more than 32"):
        choose_row([_row(40, 0.1), _row(50, 0.09)], SweepConfig())


def test_the_cluster_command_finds_the_mouth_shapes_and_writes_book_labels_table_and_gallery(tmp_path):
    prepared, out = tmp_path / "prepared", tmp_path / "patterns"
    write_synthetic_prepared(prepared)
    argv = ["cluster", "--prepared", str(prepared), "--out", str(out), "--min-samples", "20", "10"]
    argv += ["--split-parameters", "0.5", "1.0", "--merge-parameters", "1.0", "1.5", "--expected-classes", "4"]
    assert main(argv) == 0
    book = read_pattern_book(out / "patterns.json")
    assert book["faps"] == [fap for fap in FAP_IDS if fap != 48]
    translation = [FAP_IDS.index(fap) for fap in book["faps"]]
    # Every synthetic mouth shape has a pattern within the noise (8 FAP units per FAP) of it.
    for shape in SHAPES[:, translation]:
        assert np.min(np.linalg.norm(book["centroids"] - shape, axis=1)) < 30.0
    assert sum(book["counts"]) == 4 * (75 - 2)  # the train clips' valid frames
    labels = json.loads((out / "labels.json").read_text())["clips"]
    assert len(labels) == 6
    assert labels["clip0"]["labels"][10] == -1 and labels["clip0"]["labels"][12] >= 0
    table = json.loads((out / "table1.json").read_text())
    assert [row["min_samples_per_class"] for row in table["rows"]] == [20, 10]
    assert len(table["runs"]) == 8
    for name in ("table1.md", "table1.png", "gallery.png"):
        assert (out / name).stat().st_size > 0


def test_the_cluster_command_names_a_missing_fap(tmp_path, capsys):
    write_synthetic_prepared(tmp_path / "prepared")
    argv = ["cluster", "--prepared", str(tmp_path / "prepared"), "--out", str(tmp_path / "o"), "--faps", "3", "19"]
    assert main(argv) == 2
    assert "[19]" in capsys.readouterr().out
