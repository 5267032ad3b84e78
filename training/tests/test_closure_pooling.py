"""The unseen-set parts of the closure table: pauses padded to length, voices pooled, spread across voices, and
the refusal of voices that training may see. A stand-in predictor reads the opening straight from the audio."""

from dataclasses import dataclass

import numpy as np
import pytest
import soundfile

from speechface_training.closure import ClosureMetricError
from speechface_training.closure_eval import (
    Tracks,
    VoiceCorpus,
    closure_table,
    score_voice,
    spread_across_voices,
    with_trailing_silence,
)
from speechface_training.phones.timing import PhoneSegment
from speechface_training.unseen import UnseenSetError, _require_held_out, held_out_synthetic_voices

RATE_HZ = 1000.0
SCALE = 1000.0  # the audio's sample value times this is the stand-in's opening in FAP units


@dataclass
class AudioIsOpening:
    """Opening (FAP units) = SCALE × the sample at each 100 Hz frame; no width or protrusion."""

    name: str = "audio is opening"

    def tracks(self, samples: np.ndarray, sample_rate_hz: float) -> Tracks:
        times_s = np.arange(0.0, len(samples) / sample_rate_hz, 0.01)
        opening = SCALE * samples[(times_s * sample_rate_hz).astype(int)]
        return Tracks(times_s, opening, None, None, in_fap_units=True)


def _utterance(tmp_path, name: str, levels: list[tuple[str, float]], trailing_s: float = 0.1):
    """A wav whose samples hold each phone's level for 0.1 s, after 0.2 s of silence; its segments."""
    segments, samples = [PhoneSegment(0.0, 0.2, "SIL")], [np.zeros(200)]
    for index, (phone, level) in enumerate(levels):
        segments.append(PhoneSegment(0.2 + 0.1 * index, 0.3 + 0.1 * index, phone))
        samples.append(np.full(100, level))
    end_s = 0.2 + 0.1 * len(levels)
    segments.append(PhoneSegment(end_s, end_s + trailing_s, "SIL"))
    samples.append(np.zeros(int(round(trailing_s * RATE_HZ))))
    path = tmp_path / f"{name}.wav"
    soundfile.write(str(path), np.concatenate(samples), int(RATE_HZ), subtype="FLOAT")
    return path, segments


def test_a_short_last_pause_is_padded_with_silence_to_the_length_asked_and_its_segment_extended():
    samples = np.ones(1100)  # 1.1 s; speech ends at 1.0 s
    segments = [PhoneSegment(0.0, 1.0, "AA"), PhoneSegment(1.0, 1.1, "SIL")]
    padded, padded_segments = with_trailing_silence(samples, RATE_HZ, segments, 0.6)
    assert len(padded) == 1600 and not padded[1100:].any()
    assert padded_segments[-1] == PhoneSegment(1.0, 1.6, "SIL")


def test_speech_up_to_the_last_sample_gets_a_new_pause_and_a_long_pause_is_left_alone():
    padded, segments = with_trailing_silence(np.ones(500), RATE_HZ, [PhoneSegment(0.0, 0.5, "AA")], 0.6)
    assert len(padded) == 1100 and segments[-1] == PhoneSegment(0.5, 1.1, "SIL")
    long = [PhoneSegment(0.0, 0.5, "AA"), PhoneSegment(0.5, 1.5, "SIL")]
    same, same_segments = with_trailing_silence(np.ones(1500), RATE_HZ, long, 0.6)
    assert len(same) == 1500 and same_segments == long


def test_padding_the_pause_gives_the_rest_residual_a_pause_to_measure(tmp_path):
    item = _utterance(tmp_path, "u", [("AA", 0.4), ("B", 0.0), ("AE", 0.4)], trailing_s=0.1)
    assert score_voice(AudioIsOpening(), [item])["rest"] is None  # 0.1 s is no pause
    rest = score_voice(AudioIsOpening(), [item], trailing_silence_s=0.6)["rest"]
    assert rest["pauses"] == 1 and rest["residual_percent_mns0"] == 0.0 and rest["median_return_s"] == 0.0


def test_a_pool_scores_the_phones_of_its_voices_together(tmp_path):
    closes = [_utterance(tmp_path, "a", [("AA", 0.4), ("B", 0.0), ("AO", 0.5), ("M", 0.02)])]
    gapes = [_utterance(tmp_path, "b", [("AA", 0.3), ("P", 0.35), ("AE", 0.3), ("B", 0.36)])]
    table = closure_table(
        [AudioIsOpening()], {"a": closes, "b": VoiceCorpus(gapes)}, pools={"both": ["a", "b"]}, progress=False
    )
    rows = table["audio is opening"]
    assert rows["a"]["closure_auc"] == 1.0 and rows["b"]["closure_auc"] == 0.0
    pooled = score_voice(AudioIsOpening(), closes + gapes)
    assert rows["both"] == pooled
    assert rows["both"]["bilabials"] == 4 and rows["both"]["sentences"] == 2


def test_a_pool_naming_a_voice_that_is_not_scored_raises(tmp_path):
    item = _utterance(tmp_path, "a", [("AA", 0.4), ("B", 0.0)])
    with pytest.raises(ClosureMetricError, match="not scored"):
        closure_table([AudioIsOpening()], {"a": [item]}, pools={"both": ["a", "b"]}, progress=False)


def test_spread_across_voices_names_the_stillest_and_widest_voice_and_their_ratio():
    rows = {
        "calm": {"spread": {"mean_fap": 100.0, "range_5_95_fap": 200.0}},
        "lively": {"spread": {"mean_fap": 300.0, "range_5_95_fap": 500.0}},
        "energy": {"spread": None},
    }
    spread = spread_across_voices(rows)
    assert spread["voices"] == 2
    assert (spread["mean_fap_min_voice"], spread["mean_fap_max_voice"]) == ("calm", "lively")
    assert spread["mean_ratio_max_min"] == 3.0
    assert (spread["range_5_95_fap_min"], spread["range_5_95_fap_max"]) == (200.0, 500.0)
    assert spread_across_voices({"energy": {"spread": None}}) is None


def test_the_unseen_set_is_the_held_out_voices_of_the_split_and_refuses_a_train_voice():
    voices = held_out_synthetic_voices()
    assert ("festival", "ked_diphone") in voices and ("flite", "slt") in voices
    assert ("festival", "kal_diphone") not in voices and all(engine != "mbrola" for engine, _ in voices)
    for engine, voice in voices:
        _require_held_out(engine, voice)
    with pytest.raises(UnseenSetError, match="UNSEEN_VOICE_NOT_HELD_OUT"):
        _require_held_out("festival", "kal_diphone")
    with pytest.raises(UnseenSetError, match="UNSEEN_VOICE_NOT_IN_SPLIT"):
        _require_held_out("flite", "nobody")
