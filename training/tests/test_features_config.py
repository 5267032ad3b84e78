import json

import pytest

from speechface_training.features import (
    FeatureConfig,
    FeatureError,
    feature_dimension,
    feature_lookahead_seconds,
    feature_names,
    preset_config,
    preset_timing,
)


@pytest.mark.parametrize("name", ["paper", "default"])
def test_config_round_trips_through_json_unchanged(name):
    config = preset_config(name)
    text = json.dumps(config.to_dict())
    assert FeatureConfig.from_dict(json.loads(text)) == config


def test_config_json_uses_the_sidecar_camel_case_keys():
    data = preset_config("paper").to_dict()
    assert data["sampleRateHz"] == 8040.0
    assert data["windowLengthSamples"] == 156 and data["hopLengthSamples"] == 90
    assert data["rastaPlp"]["rastaNumerator"] == [0.2, 0.1, 0.0, -0.1, -0.2]
    assert data["mel"] is None


def test_paper_preset_has_18_features_split_8_lpcc_8_rplp_f0_energy():
    names = feature_names(preset_config("paper"))
    assert feature_dimension(preset_config("paper")) == 18
    assert names == [f"lpcc{n}" for n in range(1, 9)] + [f"rplp{n}" for n in range(1, 9)] + ["f0", "energy"]
    timing = preset_timing("paper")
    assert (timing.pastFrames + 1 + timing.futureFrames) * 18 == 108
    assert timing.outputFrameRateHz == 15.0


def test_default_preset_has_39_features_and_fits_the_lookahead_budget():
    config = preset_config("default")
    assert feature_dimension(config) == 39
    assert feature_names(config)[-3:] == ["f0", "voicing", "energy"]
    timing = preset_timing("default")
    lookahead_s = (timing.futureFrames * config.hopLengthSamples + config.windowLengthSamples / 2) / 16000
    assert lookahead_s + feature_lookahead_seconds(config) <= 0.060


def test_unknown_field_in_features_object_is_refused_with_its_name():
    data = preset_config("default").to_dict()
    data["surprise"] = 1
    with pytest.raises(FeatureError, match="surprise") as excinfo:
        FeatureConfig.from_dict(data)
    assert excinfo.value.code == "INVALID_FEATURE_CONFIG"


def test_missing_field_in_a_sub_config_is_refused():
    data = preset_config("default").to_dict()
    del data["pitch"]["threshold"]
    with pytest.raises(FeatureError, match="threshold"):
        FeatureConfig.from_dict(data)


def test_other_format_version_is_refused():
    data = preset_config("paper").to_dict()
    data["formatVersion"] = 2
    with pytest.raises(FeatureError, match="formatVersion"):
        FeatureConfig.from_dict(data)


def test_impossible_parameter_is_refused_on_load():
    data = preset_config("paper").to_dict()
    data["fftSize"] = 128  # below the 156-sample window
    with pytest.raises(FeatureError, match="fftSize"):
        FeatureConfig.from_dict(data)


def test_unknown_preset_names_the_choices():
    with pytest.raises(FeatureError, match="paper"):
        preset_config("fast")


@pytest.mark.parametrize(
    ("block", "key", "value"),
    [(None, "windowLengthSamples", 156.5), (None, "sampleRateHz", "8040"), ("pitch", "includeVoicing", 1),
     ("rastaPlp", "rastaNumerator", [0.2, "x"]), ("lpc", "order", True)],
)  # fmt: skip
def test_field_of_the_wrong_type_is_refused_with_its_path(block, key, value):
    data = preset_config("paper").to_dict()
    (data if block is None else data[block])[key] = value
    with pytest.raises(FeatureError, match=key):
        FeatureConfig.from_dict(data)
