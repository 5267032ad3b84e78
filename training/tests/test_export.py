import dataclasses
import json
from pathlib import Path

import numpy as np
import onnx
import onnxruntime
import pytest
import torch

from speechface_training.export import (
    ExportError,
    build_sidecar,
    export_model,
    max_torch_onnx_difference,
    random_fixture,
)
from speechface_training.features.config import FeatureConfig

FIXTURES = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "models"


@pytest.fixture(scope="module", params=["paper", "default"])
def exported(request, tmp_path_factory):
    model, description = random_fixture(request.param)
    out = tmp_path_factory.mktemp(request.param)
    onnx_path, json_path = export_model(model, description, out)
    return model, description, onnx_path, json_path


def test_onnxruntime_and_torch_agree_to_1e_5(exported):
    model, description, onnx_path, _ = exported
    session = onnxruntime.InferenceSession(str(onnx_path), providers=["CPUExecutionProvider"])
    for batch in (1, 7):  # windows distributed like normalised features
        windows = torch.randn(batch, description.window_frames, len(description.feature_names))
        with torch.no_grad():
            expected = model(windows).numpy()
        (actual,) = session.run(["output"], {"features": windows.numpy()})
        assert actual.shape == (batch, description.output_dimension)
        scale = 1 + np.sqrt(np.mean(expected.astype(np.float64) ** 2, axis=0))  # (outputs,) each output's magnitude
        assert np.max(np.abs(actual - expected) / scale) <= 1e-5


def test_the_onnx_file_is_one_file_at_opset_17_or_later_with_the_contract_names(exported):
    _, description, onnx_path, _ = exported
    proto = onnx.load(str(onnx_path), load_external_data=False)
    onnx.checker.check_model(proto)
    assert max(o.version for o in proto.opset_import if o.domain in ("", "ai.onnx")) >= 17
    assert not any(t.data_location == onnx.TensorProto.EXTERNAL for t in proto.graph.initializer)
    # and the sequence and streaming models the sidecar names, when the network has them (test_sequence_export.py,
    # test_streaming_export.py)
    sidecar = json.loads(onnx_path.with_suffix(".json").read_text())
    extra = [sidecar[kind]["modelFile"] for kind in ("sequence", "streaming") if kind in sidecar]
    written = [onnx_path.name, f"{description.name}.json", *extra]
    assert sorted(p.name for p in onnx_path.parent.iterdir()) == sorted(written)
    (graph_input,) = proto.graph.input
    dims = [d.dim_param or d.dim_value for d in graph_input.type.tensor_type.shape.dim]
    assert graph_input.name == "features"
    assert dims == ["batch", description.window_frames, len(description.feature_names)]


def test_the_sidecar_states_what_the_runtime_needs_consistently(exported):
    _, description, _, json_path = exported
    sidecar = json.loads(json_path.read_text())
    assert sidecar["format"] == "speechface-model" and sidecar["formatVersion"] == 1
    assert FeatureConfig.from_dict(sidecar["features"]).to_dict() == sidecar["features"]
    dimension = sidecar["featureDimension"]
    assert len(sidecar["featureNames"]) == len(sidecar["normalization"]["mean"]) == dimension
    assert sidecar["input"]["shape"] == ["batch", description.window_frames, dimension]
    features = sidecar["features"]
    expected = sidecar["context"]["futureFrames"] * features["hopLengthSamples"] + features["windowLengthSamples"] / 2
    expected = expected / features["sampleRateHz"] + (sidecar["smoothing"]["movingAverageFrames"] - 1) / 2 / 15
    if sidecar["decode"]["kind"] == "binary_pattern":
        assert sidecar["lookaheadSeconds"] == pytest.approx(expected, abs=1e-6)
        assert len(sidecar["patterns"]["centroids"][0]) == len(sidecar["output"]["faps"])
    else:
        assert sidecar["lookaheadSeconds"] <= 0.060


def test_a_default_model_fits_the_size_budget(exported):
    _, description, onnx_path, _ = exported
    if description.preset == "default":
        assert onnx_path.stat().st_size <= 1024 * 1024


def test_the_committed_fixture_models_are_what_the_export_command_writes(exported):
    model, description, _, json_path = exported
    committed_json = FIXTURES / f"{description.name}.json"
    regenerate = (
        "stale fixture (the feature configuration changed?): in training/ run `python -m speechface_training "
        f"export --random-fixture {description.preset} --out ../tests/fixtures/models`"
    )
    assert json.loads(committed_json.read_text()) == json.loads(json_path.read_text()), regenerate
    difference = max_torch_onnx_difference(
        model,
        FIXTURES / f"{description.name}.onnx",
        window_frames=description.window_frames,
        feature_dimension=len(description.feature_names),
    )
    assert difference <= 1e-5


def test_a_sidecar_with_a_bad_normalisation_or_pattern_book_is_refused():
    _, description = random_fixture("paper")
    bad_std = dict(description.normalization, std=[0.0] * len(description.feature_names))
    with pytest.raises(ExportError, match="std must be > 0"):
        build_sidecar(dataclasses.replace(description, normalization=bad_std))
    nan_mean = dict(description.normalization, mean=[float("nan")] * len(description.feature_names))
    with pytest.raises(ExportError, match="non-finite"):
        build_sidecar(dataclasses.replace(description, normalization=nan_mean))
    too_many = {"faps": description.output_faps, "centroids": [[0.0] * len(description.output_faps)] * 33}
    with pytest.raises(ExportError, match="do not fit in 5 bits"):
        build_sidecar(dataclasses.replace(description, patterns=too_many))
