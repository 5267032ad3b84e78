"""The sidecar schema (speechface_training/sidecar.schema.json) is the contract: Python's checks agree with it.

Cases: the shipped models (public/models), every fixture sidecar (tests/fixtures/models) and the mutated sidecars
of tests/fixtures/contract/sidecar-mutations.json, which the TypeScript suite checks the same way
(tests/unit/contract/sidecarSchema.test.ts).
"""

import copy
import json
from pathlib import Path

import numpy as np
import pytest
from jsonschema import Draft202012Validator

from speechface_training import sidecar as sidecar_module
from speechface_training.export import random_fixture
from speechface_training.sidecar import (
    SIDECAR_MAX_BYTES,
    SIDECAR_SCHEMA_PATH,
    RuntimeInputError,
    Sidecar,
    check_sidecar,
    parse_sidecar_text,
    read_sidecar,
    sidecar_json_text,
)

ROOT = Path(__file__).resolve().parents[2]
MUTATIONS = json.loads((ROOT / "tests" / "fixtures" / "contract" / "sidecar-mutations.json").read_text())["mutations"]
SIDECARS = sorted(
    path
    for path in [*(ROOT / "public" / "models").glob("*.json"), *(ROOT / "tests" / "fixtures" / "models").glob("*.json")]
    if json.loads(path.read_text()).get("format") == "speechface-model"
)
SCHEMA = Draft202012Validator(json.loads(SIDECAR_SCHEMA_PATH.read_text()))


def _expand(value):
    if isinstance(value, dict) and "$repeat" in value:
        return [copy.deepcopy(value["$repeat"]) for _ in range(value["count"])]
    if isinstance(value, dict) and "$names" in value:
        return [f"{value['$names']}{n}" for n in range(1, value["count"] + 1)]
    return value


def _parent(document, path: str):
    *parents, last = path.split(".")
    for part in parents:
        document = document[int(part)] if isinstance(document, list) else document[part]
    return document, (int(last) if isinstance(document, list) else last)


def mutated(mutation: dict) -> dict:
    sidecar = json.loads((ROOT / "tests" / "fixtures" / "models" / f"{mutation['base']}.json").read_text())
    for path, value in mutation.get("set", {}).items():
        parent, key = _parent(sidecar, path)
        parent[key] = _expand(value)
    for path in mutation.get("delete", []):
        parent, key = _parent(sidecar, path)
        del parent[key]
    return sidecar


def _accepted(value) -> bool:
    try:
        check_sidecar(value, "case")
    except RuntimeInputError as error:
        assert error.code == "MODEL_INCOMPATIBLE" and "Fix: " in str(error), error
        return False
    return True


def test_the_schema_is_a_valid_draft_2020_12_schema():
    Draft202012Validator.check_schema(json.loads(SIDECAR_SCHEMA_PATH.read_text()))


def test_the_shipped_models_and_the_fixture_models_conform():
    names = {path.stem for path in SIDECARS}
    assert {"default", "paper", "random-default", "random-paper"} <= names
    for path in SIDECARS:
        conforms = SCHEMA.is_valid(json.loads(path.read_text()))
        assert _accepted(json.loads(path.read_text())) == conforms, path
        if path.stem in ("default", "paper", "random-default", "random-paper"):
            assert conforms, f"{path}: {[e.message for e in SCHEMA.iter_errors(json.loads(path.read_text()))]}"


@pytest.mark.parametrize("mutation", MUTATIONS, ids=[m["name"] for m in MUTATIONS])
def test_python_accepts_a_mutated_sidecar_exactly_when_the_schema_does(mutation):
    sidecar = mutated(mutation)
    assert SCHEMA.is_valid(sidecar) == (mutation["schema"] == "accept"), [
        e.message for e in SCHEMA.iter_errors(sidecar)
    ]
    assert _accepted(sidecar) == (mutation["schema"] == "accept" and not mutation.get("crossField"))


def test_the_mutations_cover_the_size_limits_and_every_top_level_field():
    names = " ".join(m["name"] for m in MUTATIONS)
    for word in ("enormous featureDimension", "enormous pastFrames", "enormous output list", "enormous pattern book"):
        assert word in names
    touched = {path.split(".")[0] for m in MUTATIONS for path in [*m.get("set", {}), *m.get("delete", [])]}
    required = json.loads(SIDECAR_SCHEMA_PATH.read_text())["required"]
    assert set(required) - {"format", "formatVersion"} <= touched | {"featureNames", "featureDimension"}


def test_a_sidecar_with_nan_is_not_json_and_is_refused(tmp_path):
    text = (ROOT / "tests" / "fixtures" / "models" / "random-default.json").read_text()
    broken = tmp_path / "nan.json"
    broken.write_text(text.replace('"mean": [', '"mean": [NaN, ', 1))
    with pytest.raises(RuntimeInputError, match="not valid JSON"):
        read_sidecar(broken)


def test_the_exporter_never_writes_a_sidecar_the_schema_refuses():
    _, description = random_fixture("default")
    sidecar = json.loads(
        sidecar_json_text(json.loads((ROOT / "tests/fixtures/models/random-default.json").read_text()))
    )
    assert SCHEMA.is_valid(sidecar)
    with pytest.raises(RuntimeInputError, match="replace NaN/Infinity"):
        sidecar_json_text(dict(sidecar, metrics={"val_rmse_fap": float("nan")}))
    too_many = dict(sidecar, featureDimension=10**9)
    with pytest.raises(RuntimeInputError, match="featureDimension"):
        sidecar_json_text(too_many)
    from dataclasses import replace

    from speechface_training.export import build_sidecar

    with pytest.raises(RuntimeInputError, match="output/faps"):
        build_sidecar(replace(description, output_faps=[2, *description.output_faps[1:]]))


def test_a_read_sidecar_is_typed():
    sidecar = read_sidecar(ROOT / "tests" / "fixtures" / "models" / "random-paper.json")
    assert isinstance(sidecar, Sidecar)
    assert sidecar.features.preset == "paper" and sidecar.window_frames == 6 and sidecar.feature_dimension == 18
    assert sidecar.decode_kind == "binary_pattern" and sidecar.decode_bits == 5
    assert sidecar.patterns is not None and sidecar.patterns.centroids.shape == (29, len(sidecar.output.faps))
    assert sidecar.normalization.mean.shape == (18,) and np.all(sidecar.normalization.std > 0)
    assert sidecar.smoothing.moving_average_frames == 3


def _oversized_sidecar_text() -> str:
    """random-default.json, valid, padded with trailing spaces to one byte over SIDECAR_MAX_BYTES."""
    text = (ROOT / "tests" / "fixtures" / "models" / "random-default.json").read_text()
    return text + " " * (SIDECAR_MAX_BYTES + 1 - len(text.encode("utf-8")))


def test_a_sidecar_file_over_the_byte_cap_is_refused_with_model_load_failed_before_it_is_parsed(tmp_path, monkeypatch):
    huge = tmp_path / "huge.json"
    huge.write_text(_oversized_sidecar_text())
    monkeypatch.setattr(sidecar_module.json, "loads", lambda *_, **__: pytest.fail("the oversized sidecar was parsed"))
    with pytest.raises(RuntimeInputError, match=f"is {SIDECAR_MAX_BYTES + 1} bytes, over the 1048576 bytes") as raised:
        read_sidecar(huge)
    assert raised.value.code == "MODEL_LOAD_FAILED"


def test_sidecar_text_over_the_byte_cap_in_utf8_is_refused_with_model_load_failed_before_it_is_parsed(monkeypatch):
    # Under the cap in characters, over it in UTF-8 bytes ("é" is two).
    text = _oversized_sidecar_text().rstrip(" ")
    text = text.replace('"name": "', '"name": "' + "é" * (SIDECAR_MAX_BYTES // 2), 1)
    assert len(text) < SIDECAR_MAX_BYTES < len(text.encode("utf-8"))
    monkeypatch.setattr(sidecar_module.json, "loads", lambda *_, **__: pytest.fail("the oversized sidecar was parsed"))
    with pytest.raises(RuntimeInputError) as raised:
        parse_sidecar_text(text, "huge.json")
    assert raised.value.code == "MODEL_LOAD_FAILED"
    assert "huge.json is" in str(raised.value)
