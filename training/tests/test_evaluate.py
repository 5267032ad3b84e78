import json
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pytest
from synthetic_prepared import FAP_IDS, write_synthetic_prepared

from speechface_training.cli import main
from speechface_training.evaluate import (
    ClipData,
    EvaluationError,
    PatternOracle,
    Prediction,
    evaluate_predictor,
    evaluation_faps,
    fit_baselines,
    output_times,
    truth_at,
)
from speechface_training.video import iter_prepared

FIXTURE_MODELS = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "models"
RATE_HZ = 25.0


def _clips(prepared: Path) -> list[ClipData]:
    clips = []
    for clip in iter_prepared(prepared):
        samples, rate = clip.load_audio()
        clips.append(
            ClipData(
                clip.name,
                clip.split,
                clip.frame_times_s,
                tuple(int(f) for f in clip.fap_ids),
                clip.faps,
                clip.valid,
                samples,
                float(rate),
            )
        )
    return clips


@pytest.fixture(scope="module")
def clips(tmp_path_factory) -> list[ClipData]:
    prepared = tmp_path_factory.mktemp("prepared")
    write_synthetic_prepared(prepared, clips=10, splits=("train",) * 6 + ("test",) * 4, with_audio=True)
    return _clips(prepared)


@dataclass
class Oracle:
    """Predicts the tracked FAPs themselves, `lead_frames` output frames early."""

    lead_frames: int = 0
    name: str = "oracle"
    kind: str = "test"
    frame_rate_hz: float = RATE_HZ
    fap_ids: tuple = FAP_IDS

    def predict(self, clip: ClipData) -> Prediction:
        times = output_times(clip.duration_s, self.frame_rate_hz)
        values, _ = truth_at(clip, times + self.lead_frames / self.frame_rate_hz, self.fap_ids)
        return Prediction(times, self.fap_ids, values)


def test_truth_is_interpolated_between_video_frames_and_invalid_next_to_an_invalid_frame():
    faps = np.array([[0.0], [10.0], [np.nan], [30.0]])
    clip = ClipData(
        "c",
        "test",
        np.array([0.0, 0.04, 0.08, 0.12]),
        (3,),
        faps,
        np.array([True, True, False, True]),
        np.zeros(10),
        100.0,
    )
    values, valid = truth_at(clip, np.array([0.0, 0.02, 0.06, 0.12, 0.2]), [3])
    np.testing.assert_allclose(values[:2, 0], [0.0, 5.0], atol=1e-9)
    assert valid.tolist() == [True, True, False, True, False]


def test_a_perfect_predictor_scores_zero_error_r_one_full_pattern_accuracy_and_no_offset(clips):
    book = {"faps": [3, 4, 5], "centroids": [[0, 0, 0], [400, -150, -350], [120, -40, -90]]}
    result = evaluate_predictor(Oracle(), clips, eval_faps=[3, 4, 5, 51, 52, 53, 54], pattern_book=book)
    test = result["splits"]["test"]
    assert test["error_square"] == pytest.approx(0.0, abs=1e-9)
    assert test["mouth_opening_r"]["mean"] == pytest.approx(1.0, abs=1e-9)
    assert test["mouth_width_r"]["mean"] == pytest.approx(1.0, abs=1e-9)
    assert test["pattern_accuracy"] == pytest.approx(1.0)
    assert test["offset_ms"] is None  # the synthetic clips have invalid frames: no contiguous clip
    assert result["splits"]["train"]["clips"] == 6 and test["clips"] == 4


def test_pattern_accuracy_uses_the_book_faps_a_predictor_outputs(clips):
    book = {"faps": [3, 4, 5, 31], "centroids": [[0, 0, 0, 0], [400, -150, -350, 20], [120, -40, -90, -10]]}
    result = evaluate_predictor(Oracle(fap_ids=(3, 4, 5)), clips, eval_faps=[3, 4, 5], pattern_book=book)
    assert result["splits"]["test"]["pattern_faps_used"] == 3
    assert result["splits"]["test"]["pattern_accuracy"] == pytest.approx(1.0)


def test_a_face_lagging_the_prediction_by_two_frames_reads_as_plus_two_frames(clips):
    contiguous = [replace(clip, faps=np.nan_to_num(clip.faps), valid=np.ones_like(clip.valid)) for clip in clips]
    result = evaluate_predictor(Oracle(lead_frames=2), contiguous, eval_faps=[3, 4, 5], pattern_book=None)
    assert result["splits"]["test"]["offset_ms"] == pytest.approx(2 * 1000.0 / RATE_HZ)


def test_baselines_beat_what_they_should_and_nothing_they_should_not(clips):
    train = [clip for clip in clips if clip.split == "train"]
    mean_face, energy_jaw = fit_baselines(train, FAP_IDS, frame_rate_hz=RATE_HZ)
    eval_faps = [3, 4, 5, 51, 52]
    scores = {
        predictor.name: evaluate_predictor(predictor, clips, eval_faps=eval_faps, pattern_book=None)["splits"]["test"]
        for predictor in (mean_face, energy_jaw, Oracle())
    }
    # The synthetic audio is louder when the mouth is open: the energy jaw must beat the mean face there...
    assert scores["energy jaw"]["error_square"] < 0.8 * scores["mean face"]["error_square"]
    assert scores["energy jaw"]["mouth_opening_r"]["mean"] > 0.5
    # ...and nothing beats the truth; a constant face has no correlation.
    assert scores["oracle"]["error_square"] < scores["energy jaw"]["error_square"]
    assert scores["mean face"]["mouth_opening_r"]["clips"] == 0
    contiguous = [replace(clip, faps=np.nan_to_num(clip.faps), valid=np.ones_like(clip.valid)) for clip in clips]
    mean_offset = evaluate_predictor(mean_face, contiguous, eval_faps=eval_faps, pattern_book=None)
    assert mean_offset["splits"]["test"]["offset_ms"] is None  # a constant face has no lag


def test_the_energy_jaw_gains_nothing_when_the_audio_is_unrelated_to_the_face(clips):
    # Each clip gets the next clip's audio: real loudness, unrelated to this face.
    unrelated = [replace(clip, samples=clips[(index + 1) % len(clips)].samples) for index, clip in enumerate(clips)]
    train = [clip for clip in unrelated if clip.split == "train"]
    mean_face, energy_jaw = fit_baselines(train, FAP_IDS, frame_rate_hz=RATE_HZ)
    mean_error = evaluate_predictor(mean_face, unrelated, eval_faps=[3, 4, 5], pattern_book=None)
    energy_error = evaluate_predictor(energy_jaw, unrelated, eval_faps=[3, 4, 5], pattern_book=None)
    assert energy_error["splits"]["test"]["error_square"] > mean_error["splits"]["test"]["error_square"] - 0.02


def test_the_pattern_oracle_scores_exactly_the_clustering_error_of_its_book(clips):
    book = {"faps": [3, 4, 5], "centroids": [[0.0, 0.0, 0.0], [400.0, -150.0, -350.0]]}
    result = evaluate_predictor(PatternOracle(book, RATE_HZ), clips, eval_faps=[3, 4, 5], pattern_book=book)
    test = result["splits"]["test"]
    assert test["pattern_accuracy"] == pytest.approx(1.0)
    # The synthetic "wide" shape (120, -40, -90) has no pattern of its own: the oracle's error is not 0.
    assert 0.05 < test["error_square"] < 0.5


def test_evaluation_faps_are_those_every_model_predicts_and_the_data_tracks():
    models = [Oracle(fap_ids=(3, 4, 5, 48)), Oracle(fap_ids=(4, 5, 48, 51))]
    assert evaluation_faps(models, [3, 4, 5, 48, 51], None) == [4, 5]  # 48, a rotation, is left out
    assert evaluation_faps(models, [3, 4, 5, 48, 51], [4, 48]) == [4, 48]
    with pytest.raises(EvaluationError, match="not tracked"):
        evaluation_faps(models, [3, 4], [19])


def test_the_evaluate_command_scores_baselines_and_models_and_writes_the_report(tmp_path):
    prepared, out = tmp_path / "prepared", tmp_path / "report"
    write_synthetic_prepared(prepared, clips=4, splits=("train", "train", "test", "test"), with_audio=True)
    argv = ["evaluate", "--prepared", str(prepared), "--out", str(out)]
    argv += [
        "--model",
        str(FIXTURE_MODELS / "random-paper.json"),
        "--model",
        str(FIXTURE_MODELS / "random-default.json"),
    ]
    assert main(argv) == 0
    report = json.loads((out / "evaluation.json").read_text())
    assert [p["name"] for p in report["predictors"]][:2] == ["mean face", "energy jaw"]
    assert len(report["predictors"]) == 4
    assert report["evalFaps"] == [3, 4, 5, 31]
    for predictor in report["predictors"]:
        assert set(predictor["splits"]) == {"train", "test"}
        assert np.isfinite(predictor["splits"]["test"]["error_square"])
    markdown = (out / "evaluation.md").read_text()
    assert "Table 2" in markdown and "energy jaw" in markdown
    assert (out / "fig6.png").stat().st_size > 0


def test_the_evaluate_command_refuses_a_missing_prepared_folder(tmp_path, capsys):
    assert main(["evaluate", "--prepared", str(tmp_path / "none"), "--out", str(tmp_path / "o")]) == 2
    assert "prepare" in capsys.readouterr().out


def _sidecar_copy(tmp_path: Path, change) -> Path:
    """random-default.{json,onnx} copied into tmp_path with `change(sidecar)` applied to the JSON."""
    sidecar = json.loads((FIXTURE_MODELS / "random-default.json").read_text())
    change(sidecar)
    (tmp_path / "random-default.onnx").write_bytes((FIXTURE_MODELS / "random-default.onnx").read_bytes())
    path = tmp_path / "changed.json"
    path.write_text(json.dumps(sidecar))
    return path


def test_evaluate_refuses_a_sidecar_whose_preset_its_features_contradict_naming_both_and_the_fix(tmp_path, capsys):
    from speechface_training.evaluate import ModelPredictor

    def claim_paper(sidecar):
        sidecar["preset"] = "paper"

    path = _sidecar_copy(tmp_path, claim_paper)
    with pytest.raises(EvaluationError, match="MODEL_PRESET_MISMATCH") as raised:
        ModelPredictor(path)
    message = str(raised.value)
    assert "preset 'paper'" in message and "features preset 'default'" in message
    assert "decode.kind is 'direct'; preset 'paper' decodes 'binary_pattern'" in message
    assert "Fix: re-export the model" in message

    prepared = tmp_path / "prepared"
    write_synthetic_prepared(prepared, with_audio=True)
    assert main(["evaluate", "--prepared", str(prepared), "--out", str(tmp_path / "out"), "--model", str(path)]) == 2
    assert "MODEL_PRESET_MISMATCH" in capsys.readouterr().out


def test_evaluate_refuses_features_that_differ_from_the_named_preset(tmp_path):
    from speechface_training.evaluate import ModelPredictor

    def other_hop(sidecar):
        sidecar["features"]["hopLengthSamples"] = 200

    with pytest.raises(EvaluationError, match=r"its features differ from preset 'default' in \['hopLengthSamples'\]"):
        ModelPredictor(_sidecar_copy(tmp_path, other_hop))
    assert ModelPredictor(FIXTURE_MODELS / "random-default.json").fap_ids  # the unchanged model is accepted


def _closure_row(auc, depth, rest_percent=None, back_s=None, mean=None):
    return {
        "closure_auc": auc,
        "closure_depth_percent": depth,
        "bilabials": 10,
        "labiodental_auc": 0.9,
        "rounding_width_auc": 0.8,
        "rounding_protrusion_auc": 0.7,
        "rest": None if rest_percent is None else {"residual_percent_mns0": rest_percent, "median_return_s": back_s},
        "spread": None if mean is None else {"mean_fap": mean, "range_5_95_fap": 2 * mean},
    }


def test_the_issue9_table_gives_each_predictor_its_s1_figures_closure_per_voice_worst_rest_and_spread():
    from speechface_training.evaluate_report import issue9_markdown, issue9_rows

    def s1(r):
        return {"test": {"clips": 3, "error_square": 0.5, "mouth_opening_r": {"mean": r, "median": r},
                         "mouth_width_r": {"mean": 0.4, "median": 0.4}}}  # fmt: skip

    results = [{"name": "live", "splits": s1(0.9)}, {"name": "energy jaw", "splits": s1(0.6)}]
    closure = {
        "live": {
            "ked": _closure_row(0.98, 5.0, 0.2, 0.1, 150.0),
            "slt": _closure_row(0.94, 12.0, 0.5, None, 300.0),
            "all": _closure_row(0.96, 8.0),
        },
        "energy envelope": {
            "ked": _closure_row(0.99, 6.0),
            "slt": _closure_row(0.8, 20.0),
            "all": _closure_row(0.9, 9),
        },
    }
    rows = issue9_rows(results, closure, synthetic_voices=["ked", "slt"], pools={"all": ["ked", "slt"]})
    live, energy = rows
    assert live["s1"]["mouth_opening_r"] == 0.9 and energy["s1"]["mouth_opening_r"] == 0.6  # the energy jaw's
    assert live["closure"]["slt"] == {"auc": 0.94, "depth_percent": 12.0, "bilabials": 10}
    assert live["rest_residual_percent_mns0"] == {"median": 0.35, "worst": 0.5}
    assert live["return_s"]["never_returned_voices"] == 1 and live["return_s"]["worst"] is None
    assert live["labiodental_auc"] == 0.9  # of the pool of every synthetic voice
    assert live["spread"]["mean_ratio_max_min"] == 2.0 and energy["spread"] is None
    assert live["spread_by_pool"] == {}  # the only pool is the synthetic voices themselves
    markdown = issue9_markdown(rows, synthetic_voices=["ked", "slt"], pools=["all"])
    assert "| live | 0.900 / 0.900 | 0.400 | 0.500 | 0.3 / 0.5 | 0.10 / never |" in markdown
    assert "| live | 0.980 / 5 % | 0.940 / 12 % | 0.960 / 8 % |" in markdown


def test_evaluate_unseen_appends_the_issue9_table_for_every_model_and_the_energy_envelope(tmp_path, monkeypatch):
    import soundfile

    import speechface_training.unseen as unseen_module
    from speechface_training.closure_eval import VoiceCorpus
    from speechface_training.phones.timing import PhoneSegment

    rng = np.random.default_rng(3)
    phones = ["AA", "B", "AE", "M", "F", "UW", "IY", "P", "AO"]
    segments = [PhoneSegment(0.0, 0.2, "SIL")]
    segments += [PhoneSegment(0.2 + 0.1 * i, 0.3 + 0.1 * i, p) for i, p in enumerate(phones)]
    segments.append(PhoneSegment(1.1, 1.8, "SIL"))
    voices = {}
    for voice in ("voice-a", "voice-b"):
        path = tmp_path / f"{voice}.wav"
        samples = np.concatenate([np.zeros(3200), 0.3 * rng.standard_normal(14400), np.zeros(11200)])
        soundfile.write(str(path), samples, 16000)
        voices[voice] = VoiceCorpus([(path, segments)], 0.6)
    built = unseen_module.UnseenSet(synthetic=voices, description=["two test voices"])
    monkeypatch.setattr(unseen_module, "unseen_set", lambda *args, **kwargs: built)

    prepared, out = tmp_path / "prepared", tmp_path / "report"
    write_synthetic_prepared(prepared, clips=4, splits=("train", "train", "test", "test"), with_audio=True)
    model = str(FIXTURE_MODELS / "random-default.json")
    assert main(["evaluate", "--prepared", str(prepared), "--out", str(out), "--model", model, "--unseen"]) == 0
    unseen = json.loads((out / "evaluation.json").read_text())["data"]["unseen"]
    assert unseen["voices"] == ["voice-a", "voice-b"]
    assert [row["predictor"] for row in unseen["issue9"]] == ["random-default", "energy envelope"]
    assert set(unseen["issue9"][0]["closure"]) == {"voice-a", "voice-b", unseen_module.SYNTHETIC_POOL}
    assert unseen["issue9"][1]["s1"]["clips"] == 2  # the energy jaw's test clips
    markdown = (out / "evaluation.md").read_text()
    assert "## Issue 9 table: unseen data only" in markdown and "| random-default | voice-a |" in markdown


def test_a_cached_prediction_is_reused_until_the_model_or_the_audio_changes(tmp_path, monkeypatch):
    import speechface_training.runtime as runtime
    from speechface_training import prediction_cache

    sidecar = _sidecar_copy(tmp_path, lambda sidecar: None)
    samples = np.random.default_rng(0).standard_normal(16000) * 0.1
    calls = []
    real = runtime.predict_faps
    monkeypatch.setattr(runtime, "predict_faps", lambda *args: calls.append(args) or real(*args))
    prediction_cache.use_cache(tmp_path / "cache")
    try:
        first = prediction_cache.predict(sidecar, samples, 16000.0)
        again = prediction_cache.predict(sidecar, samples, 16000.0)
        assert len(calls) == 1
        for a, b in zip(first, again, strict=True):
            np.testing.assert_array_equal(a, b)
        prediction_cache.predict(sidecar, samples * 0.5, 16000.0)
        assert len(calls) == 2  # other audio
        changed = json.loads(sidecar.read_text())
        changed["metrics"] = {"split": "test", "errorSquare": 0.5}  # figures written beside the model
        sidecar.write_text(json.dumps(changed))
        prediction_cache.predict(sidecar, samples, 16000.0)
        assert len(calls) == 2
        changed["name"] = "renamed"
        sidecar.write_text(json.dumps(changed))
        prediction_cache.predict(sidecar, samples, 16000.0)
        assert len(calls) == 2  # the same model under another name
        changed["smoothing"] = {"kind": "linear_interpolation", "movingAverageFrames": 3}
        sidecar.write_text(json.dumps(changed))
        prediction_cache.predict(sidecar, samples, 16000.0)
        assert len(calls) == 3  # another model
    finally:
        prediction_cache.use_cache(None)


def test_the_robustness_table_gives_each_condition_per_model_with_its_ratio_to_clean():
    from speechface_training.robustness import robustness_markdown

    result = {"split": "test", "clips": 2, "faps": [4, 5], "errorSquare": {
        "clean": {"live": 0.5, "paper": 0.8}, "gain -20 dB": {"live": 0.6, "paper": 0.8}}}  # fmt: skip
    markdown = robustness_markdown(result)
    assert "| condition | live | paper |" in markdown
    assert "| clean | 0.5000 | 0.8000 |" in markdown
    assert "| gain -20 dB | 0.6000 (1.20×) | 0.8000 (1.00×) |" in markdown


def test_a_pool_of_speakers_with_their_own_sentences_gets_its_own_spread_line():
    from speechface_training.evaluate_report import issue9_markdown, issue9_rows

    closure = {"live": {"ked": _closure_row(0.98, 5.0, 0.2, 0.1, 150.0), "s1": _closure_row(0.9, 9.0, mean=100.0),
                        "s2": _closure_row(0.9, 9.0, mean=250.0), "speakers": _closure_row(0.9, 9.0)}}  # fmt: skip
    pools = {"speakers": ["s1", "s2"]}
    rows = issue9_rows([], closure, synthetic_voices=["ked"], pools=pools)
    assert rows[0]["spread_by_pool"]["speakers"]["mean_ratio_max_min"] == 2.5
    markdown = issue9_markdown(rows, synthetic_voices=["ked"], pools=list(pools))
    assert "live, speakers (2, each its own sentences): mean opening per speaker 100 – 250 FAP units (2.50)" in markdown


def test_the_goal_lines_hold_live_and_playback_to_their_own_closure_auc_and_skip_other_models():
    from speechface_training.evaluate_report import issue9_goals, issue9_rows

    def closure():
        return {"ked": _closure_row(0.96, 5.0, 0.2, 0.1, 150.0), "slt": _closure_row(0.975, 20.0, 3.0, None, 300.0)}

    s1 = {"clips": 3, "error_square": 0.5, "mouth_opening_r": {"mean": 0.93, "median": 0.93},
          "mouth_width_r": {"mean": 0.4, "median": 0.4}}  # fmt: skip
    results = [{"name": name, "splits": {"test": s1}} for name in ("live", "ship-playback")]
    table = {"live": closure(), "ship-playback": closure(), "default": closure()}
    lines = issue9_goals(issue9_rows(results, table, synthetic_voices=["ked", "slt"], pools={}))
    assert len(lines) == 2
    live, playback = lines
    assert "s1 opening r 0.930 (≥ 0.92: met)" in live
    assert (
        "closure AUC ≥ 0.95 on 2 of 2" in live
        and "closure AUC ≥ 0.97 on 1 of 2 voices/pools (lowest 0.960, ked)" in playback
    )
    assert "depth ≤ 15 % on 1 of 2 (largest 20 %, slt)" in live
    assert "rest residual worst 3.0 % MNS0 (≤ 2 %: missed)" in live and "never on some voice" in live
