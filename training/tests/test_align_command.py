from speechface_training.commands.align import grid_clips, librispeech_files
from speechface_training.phones.voice_split import librispeech_split


def test_grid_clips_of_chosen_splits_are_those_split_tsv_puts_there(tmp_path):
    (tmp_path / "clips").mkdir()
    rows = [("bbaf2n", "train"), ("bbaf3s", "test"), ("bbal6n", "val"), ("bbal7s", "train")]
    (tmp_path / "split.tsv").write_text("clip\tsplit\n" + "".join(f"{c}\t{s}\n" for c, s in rows), encoding="utf-8")
    for clip, _ in rows:
        (tmp_path / "clips" / f"{clip}.mp4").write_bytes(b"")
    assert [c.stem for c in grid_clips(tmp_path, ["train", "val"])] == ["bbaf2n", "bbal6n", "bbal7s"]
    assert len(grid_clips(tmp_path, None)) == 4


def test_librispeech_files_of_chosen_splits_are_the_speakers_the_voice_split_puts_there(tmp_path):
    for name in ("19-198-0000", "40-222-0001", "26-495-0002"):  # speakers 19, 26 train; 40 test
        folder = tmp_path / "train-clean-100" / name.split("-")[0]
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{name}.flac").write_bytes(b"")
    assert [librispeech_split(s) for s in ("19", "26", "40")] == ["train", "train", "test"]
    assert [f.stem for f in librispeech_files(tmp_path, ["train"])] == ["19-198-0000", "26-495-0002"]
    assert [f.stem for f in librispeech_files(tmp_path, ["test"])] == ["40-222-0001"]
    assert len(librispeech_files(tmp_path, None)) == 3
