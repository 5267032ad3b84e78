"""Festival synthesis with exact phone timings (needs Debian festival + voices: scripts/setup-system.sh)."""

import shutil

import pytest
import soundfile

from speechface_training.phones import festival
from speechface_training.phones.festival import Sentence, SynthesisError, synthesize_corpus
from speechface_training.phones.timing import SILENCE, read_phone_tsv

VOICE = "kal_diphone"


def _require_festival():
    if shutil.which("festival") is None:
        pytest.fail("festival is not installed: run scripts/setup-system.sh")


def test_a_sentence_gets_a_wav_and_phone_timings_that_cover_it(tmp_path):
    _require_festival()
    [(wav_path, tsv_path)] = synthesize_corpus([Sentence("bob", "Bob made a map.")], VOICE, tmp_path, progress=False)
    segments = read_phone_tsv(tsv_path)
    samples, sample_rate_hz = soundfile.read(str(wav_path))
    spoken = [segment.phone for segment in segments if segment.phone != SILENCE]
    assert spoken == ["B", "AA", "B", "M", "EY", "D", "AH", "M", "AE", "P"]
    assert segments[0].start_s == 0.0 and segments[-1].phone == SILENCE
    # The last phone ends at the last sample (within one sample), trailing silence included.
    assert segments[-1].end_s == pytest.approx(len(samples) / sample_rate_hz, abs=1.5 / sample_rate_hz)
    assert segments[-1].end_s - segments[-1].start_s >= festival.TRAILING_SILENCE_S
    assert {segment.word for segment in segments if segment.phone == "M"} == {"made", "map"}


def test_a_finished_sentence_is_not_synthesised_again(tmp_path, monkeypatch):
    _require_festival()
    sentences = [Sentence("a", "Pam saw a bat.")]
    synthesize_corpus(sentences, VOICE, tmp_path, progress=False)

    def refuse(*args, **kwargs):
        raise AssertionError("synthesised a cached sentence")

    monkeypatch.setattr(festival, "synthesize_sentence", refuse)
    assert synthesize_corpus(sentences, VOICE, tmp_path, progress=False)[0][1].is_file()


def test_an_unknown_voice_names_the_installed_ones_and_the_setup_script(tmp_path):
    _require_festival()
    with pytest.raises(SynthesisError, match="setup-system.sh") as excinfo:
        festival.synthesize_sentence("hello", "no_such_voice", tmp_path / "x.wav")
    assert VOICE in str(excinfo.value)


def test_without_festival_the_error_says_to_run_setup_system(monkeypatch):
    monkeypatch.setattr(festival.shutil, "which", lambda name: None)
    with pytest.raises(SynthesisError, match="scripts/setup-system.sh"):
        festival.require_festival()
