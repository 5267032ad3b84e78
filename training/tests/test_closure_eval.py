"""The closure command on one Festival sentence: the shipped default model and the energy envelope."""

import json
import shutil
from pathlib import Path

import pytest

from speechface_training.cli import main

MODELS = Path(__file__).resolve().parents[2] / "public" / "models"


def test_closure_command_writes_a_table_with_every_predictor(tmp_path, capsys):
    if shutil.which("festival") is None:
        pytest.fail("festival is not installed: run scripts/setup-system.sh")
    sentences = tmp_path / "sentences.tsv"
    sentences.write_text("s1\tBob bought a big map of the bay.\n", encoding="utf-8")
    code = main(
        ["closure", "--model", str(MODELS / "default.json"), "--voices", "ked_diphone"]
        + ["--sentences", str(sentences), "--voices-dir", str(tmp_path / "voices"), "--out", str(tmp_path / "out")]
    )
    assert code == 0
    table = json.loads((tmp_path / "out" / "closure.json").read_text(encoding="utf-8"))
    assert set(table) == {"default", "energy envelope"}
    row = table["default"]["ked_diphone"]
    assert row["bilabials"] >= 5 and row["open_vowels"] >= 3
    assert 0.0 <= row["closure_auc"] <= 1.0
    assert row["rest"]["pauses"] == 1 and row["spread"]["range_5_95_fap"] > 0
    assert table["energy envelope"]["ked_diphone"]["rest"] is None  # RMS has no MNS0 scale
    assert "| default | ked_diphone |" in capsys.readouterr().out
