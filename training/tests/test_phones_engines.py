"""flite and espeak-ng sentences with phone timings aligned by pocketsphinx (needs scripts/setup-system.sh)."""

import shutil

import pytest
import soundfile

from speechface_training.phones.engines import synthesize_aligned, synthesize_aligned_corpus
from speechface_training.phones.festival import Sentence, SynthesisError
from speechface_training.phones.timing import SILENCE, read_phone_tsv

SPOKEN = ["B", "AA", "B", "M", "EY", "D", "AH", "M", "AE", "P"]


@pytest.mark.parametrize(("engine", "voice"), [("flite", "rms"), ("espeak-ng", "en-us")])
def test_every_word_is_aligned_within_the_audio(tmp_path, engine, voice):
    if shutil.which(engine) is None:
        pytest.fail(f"{engine} is not installed: run scripts/setup-system.sh")
    sentences = [Sentence("s", "Bob made a map.")]
    [(wav_path, tsv_path)] = synthesize_aligned_corpus(sentences, engine, voice, tmp_path, progress=False)
    segments = read_phone_tsv(tsv_path)
    samples, sample_rate_hz = soundfile.read(str(wav_path))
    assert [segment.phone for segment in segments if segment.phone != SILENCE] == SPOKEN
    assert segments[0].start_s >= 0.0 and segments[-1].end_s <= len(samples) / sample_rate_hz + 1e-6
    assert wav_path.parent.name == f"{engine}-{voice}"


def test_an_unknown_flite_voice_is_refused_not_replaced_by_the_default(tmp_path):
    if shutil.which("flite") is None:
        pytest.fail("flite is not installed: run scripts/setup-system.sh")
    with pytest.raises(SynthesisError, match="no voice 'nosuch'"):
        synthesize_aligned("flite", "nosuch", "hello", tmp_path / "a.wav")


def test_mbrola_voices_are_never_synthesised_for_training(tmp_path):
    with pytest.raises(SynthesisError, match="evaluation only"):
        synthesize_aligned("espeak-ng", "mb-us1", "hello", tmp_path / "a.wav")


def test_a_sentence_the_aligner_refuses_is_left_out_and_not_tried_again(tmp_path, monkeypatch):
    from speechface_training.phones import engines
    from speechface_training.phones.sphinx import AlignmentError
    from speechface_training.phones.timing import PhoneSegment

    calls = []

    def speak(engine, voice, text, wav_path):
        calls.append(text)
        if text == "mumble":
            raise AlignmentError("pocketsphinx found no alignment of these words to this audio: check the text")
        wav_path.parent.mkdir(parents=True, exist_ok=True)
        wav_path.write_bytes(b"RIFF")
        return [PhoneSegment(0.0, 0.1, "B", "bob")]

    monkeypatch.setattr(engines, "synthesize_aligned", speak)
    sentences = [Sentence("a", "bob"), Sentence("b", "mumble"), Sentence("c", "bob")]
    done = synthesize_aligned_corpus(sentences, "flite", "rms", tmp_path, progress=False)
    assert [wav.stem for wav, _ in done] == ["a", "c"]
    assert "no alignment" in (tmp_path / "flite-rms" / "b.refused").read_text(encoding="utf-8")
    synthesize_aligned_corpus(sentences, "flite", "rms", tmp_path, progress=False)
    assert calls == ["bob", "mumble", "bob"]
