"""The written split by speaker and by voice matches the rules of phones/voice_split.py."""

import csv
from pathlib import Path

import pytest

from speechface_training.phones.voice_split import (
    SPLITS,
    SYNTHETIC_VOICES,
    festival_voices_in,
    librispeech_split,
    split_of,
)

SPLIT_FILE = Path(__file__).resolve().parents[1] / "speechface_training" / "reference" / "voice-split.tsv"


def _rows():
    lines = [line for line in SPLIT_FILE.read_text(encoding="utf-8").splitlines() if not line.startswith("#")]
    return list(csv.DictReader(lines, delimiter="\t"))


def test_the_written_split_lists_every_synthetic_voice_on_its_side():
    written = {(row["corpus"], row["voice"]): row["split"] for row in _rows()}
    for entry in SYNTHETIC_VOICES:
        assert written[(entry.corpus, entry.voice)] == entry.split


def test_librispeech_speakers_are_split_by_the_hash_of_their_id():
    rows = [row for row in _rows() if row["corpus"] == "librispeech"]
    assert len(rows) == 261
    assert all(row["split"] == librispeech_split(row["voice"]) for row in rows)
    counts = {split: sum(row["split"] == split for row in rows) for split in ("train", "val", "test")}
    assert counts["train"] > 150 and counts["val"] > 10 and counts["test"] > 10


def test_mbrola_voices_are_held_out_only():
    assert all(entry.split == "held-out" for entry in SYNTHETIC_VOICES if entry.corpus == "mbrola")


def test_one_speaker_behind_two_engines_is_on_one_side():
    assert split_of("festival", "kal_diphone") == split_of("flite", "kal") == split_of("flite", "kal16")
    assert split_of("festival", "cmu_us_slt_arctic_hts") == split_of("flite", "slt") == "held-out"


def test_held_out_festival_voices_exist_for_the_closure_table():
    assert festival_voices_in("held-out") and festival_voices_in("train")
    assert all(entry.split in SPLITS for entry in SYNTHETIC_VOICES)


def test_an_unlisted_voice_is_refused():
    with pytest.raises(KeyError, match="voice_split.py"):
        split_of("flite", "unknown")


def test_no_train_voice_is_a_variant_of_a_held_out_voice_or_variant():
    held_out = [entry.voice for entry in SYNTHETIC_VOICES if entry.corpus == "espeak-ng" and entry.split == "held-out"]
    held_bases = {voice.split("+")[0] for voice in held_out if "+" not in voice}
    held_variants = {voice.split("+")[1] for voice in held_out if "+" in voice}
    train = [entry.voice for entry in SYNTHETIC_VOICES if entry.corpus == "espeak-ng" and entry.split == "train"]
    assert any("+" in voice for voice in train)  # the female variants
    for voice in train:
        base, _, variant = voice.partition("+")
        assert base not in held_bases and variant not in held_variants, voice
