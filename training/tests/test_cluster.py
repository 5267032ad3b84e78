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


def test_the_chosen_row_is_the_fewest_classes_on_the_flat_part_of_the_error_curve():
    rows = [_row(18, 0.40), _row(21, 0.35), _row(23, 0.30), _row(29, 0.295), _row(33, 0.29)]
    # 33 classes do not fit 5 bits; of the rest the lowest error is 0.295, and 23 is within 5 % of it.
    assert choose_row(rows, SweepConfig())["classes"] == 23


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
