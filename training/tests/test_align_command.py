from speechface_training.commands.align import grid_clips


def test_grid_clips_of_chosen_splits_are_those_split_tsv_puts_there(tmp_path):
    (tmp_path / "clips").mkdir()
    rows = [("bbaf2n", "train"), ("bbaf3s", "test"), ("bbal6n", "val"), ("bbal7s", "train")]
    (tmp_path / "split.tsv").write_text("clip\tsplit\n" + "".join(f"{c}\t{s}\n" for c, s in rows), encoding="utf-8")
    for clip, _ in rows:
        (tmp_path / "clips" / f"{clip}.mp4").write_bytes(b"")
    assert [c.stem for c in grid_clips(tmp_path, ["train", "val"])] == ["bbaf2n", "bbal6n", "bbal7s"]
    assert len(grid_clips(tmp_path, None)) == 4
