"""scripts/ship-model.py: an exported model becomes a shipped one (NAME.{json,onnx,sequence.onnx,streaming.onnx} and
its card) under its shipped name, and a file over the 1 MB a shipped model may take is refused."""

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FIXTURE = ROOT / "tests" / "fixtures" / "models" / "random-default.json"
spec = importlib.util.spec_from_file_location("ship_model", ROOT / "scripts" / "ship-model.py")
ship_model = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ship_model)

SUMMARY = {
    "source": "a test summary",
    "headline_markdown": "| predictor | r |\n| --- | --- |\n| random-default | 0.5 |\n| default | 0.9 |\n",
}


def test_shipping_renames_the_files_and_the_sidecar_and_writes_the_card_with_the_unseen_table(tmp_path):
    card = ship_model.ship(
        FIXTURE, "live", tmp_path, summary=SUMMARY, limits=["a limit"], renames={"random-default": "live"}
    )
    source = json.loads(FIXTURE.read_text())
    shipped = json.loads((tmp_path / "live.json").read_text())
    assert sorted(path.name for path in tmp_path.iterdir()) == [
        "live.json",
        "live.md",
        "live.onnx",
        "live.sequence.onnx",
        "live.streaming.onnx",
    ]
    networks = (shipped["sequence"]["modelFile"], shipped["streaming"]["modelFile"])
    assert (shipped["name"], shipped["modelFile"], networks) == (
        "live",
        "live.onnx",
        ("live.sequence.onnx", "live.streaming.onnx"),
    )
    renamed = ("name", "modelFile", "sequence", "streaming")
    assert {k: v for k, v in shipped.items() if k not in renamed} == {
        k: v for k, v in source.items() if k not in renamed
    }
    assert (tmp_path / "live.onnx").read_bytes() == (FIXTURE.parent / source["modelFile"]).read_bytes()
    text = card.read_text()
    assert "## On unseen data (issue 9)" in text and "| live | 0.5 |" in text and "- a limit" in text
    assert text.index("## On unseen data") < text.index("## Known limits")


def test_shipping_refuses_a_network_over_the_size_limit_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.setattr(ship_model, "MAX_BYTES", 1000)
    with pytest.raises(SystemExit, match=r"random-default\.onnx is \d+ bytes, over the 1 MB"):
        ship_model.ship(FIXTURE, "playback", tmp_path / "out", summary=None, limits=[])
    assert not (tmp_path / "out").exists()
