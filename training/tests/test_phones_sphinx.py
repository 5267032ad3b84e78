"""pocketsphinx alignment measured against Festival's exact timings on one short sentence."""

import shutil

import pytest
import soundfile

from speechface_training.phones.agreement import alignment_agreement
from speechface_training.phones.festival import Sentence, synthesize_corpus
from speechface_training.phones.sphinx import (
    AlignmentError,
    align_words,
    confident_phones,
    normalize_words,
    phone_loop,
)
from speechface_training.phones.timing import PhoneSegment, merge_silences, read_phone_tsv


@pytest.fixture(scope="module")
def festival_sentence(tmp_path_factory):
    if shutil.which("festival") is None:
        pytest.fail("festival is not installed: run scripts/setup-system.sh")
    folder = tmp_path_factory.mktemp("voices")
    text = "Bob bought a big map of the bay."
    [(wav_path, tsv_path)] = synthesize_corpus([Sentence("s", text)], "ked_diphone", folder, progress=False)
    samples, sample_rate_hz = soundfile.read(str(wav_path))
    return samples, sample_rate_hz, read_phone_tsv(tsv_path), text


def test_words_are_lower_cased_without_punctuation():
    assert normalize_words("Mom's van, Paul!") == ["mom's", "van", "paul"]


def test_forced_alignment_agrees_with_exact_festival_timings(festival_sentence):
    samples, sample_rate_hz, exact, text = festival_sentence
    aligned = align_words(samples, sample_rate_hz, normalize_words(text))
    agreement = alignment_agreement([exact], [merge_silences(p.segment for p in aligned)])
    # On the Festival voices the aligner's median boundary error is about 11 ms (training/README.md).
    assert agreement.median_boundary_error_ms < 30.0
    assert agreement.midpoint_label_match > 0.8


def test_a_word_missing_from_cmudict_is_named(festival_sentence):
    samples, sample_rate_hz, _, _ = festival_sentence
    with pytest.raises(AlignmentError, match="zzqxv"):
        align_words(samples, sample_rate_hz, ["bob", "zzqxv"])


def test_agreement_of_an_alignment_with_itself_is_perfect(festival_sentence):
    exact = festival_sentence[2]
    agreement = alignment_agreement([exact], [exact])
    assert agreement.median_boundary_error_ms == pytest.approx(0.0)
    assert agreement.midpoint_label_match == pytest.approx(1.0)


def test_confident_phones_keep_the_words_a_phone_loop_agrees_with(festival_sentence):
    samples, sample_rate_hz, _, text = festival_sentence
    aligned = align_words(samples, sample_rate_hz, normalize_words(text))
    everything = merge_silences(p.segment for p in aligned)
    assert confident_phones(aligned, everything, min_agreement=1.0) == everything  # agrees with itself
    # A loop that hears only silence agrees with no word: only the pauses are kept.
    silence = [PhoneSegment(0.0, float(len(samples) / sample_rate_hz), "SIL")]
    kept = confident_phones(aligned, silence, min_agreement=0.5)
    assert kept and all(segment.phone == "SIL" for segment in kept)
    assert confident_phones(aligned, silence, min_agreement=0.0) == everything


def test_the_phone_loop_hears_the_bilabials_of_the_sentence(festival_sentence):
    samples, sample_rate_hz, exact, _ = festival_sentence
    loop = phone_loop(samples, sample_rate_hz)
    assert loop[0].phone == "SIL" and loop[-1].phone == "SIL"
    assert sum(segment.phone in {"B", "M", "P"} for segment in loop) >= 3
    assert loop[-1].end_s == pytest.approx(exact[-1].end_s, abs=0.05)
