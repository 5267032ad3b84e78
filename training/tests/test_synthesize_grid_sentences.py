from speechface_training.commands.synthesize import grid_train_sentences


def test_grid_sentences_are_the_words_of_every_other_train_clip_by_name(tmp_path):
    (tmp_path / "align").mkdir()
    rows = [("bbaf2n", "train"), ("bbaf3s", "test"), ("bbal6n", "train"), ("bbal7s", "train"), ("bbaz4n", "val")]
    (tmp_path / "split.tsv").write_text("clip\tsplit\n" + "".join(f"{c}\t{s}\n" for c, s in rows), encoding="utf-8")
    for clip, _ in rows:
        words = f"0 100 sil\n100 200 bin\n200 300 {clip}\n300 400 sp\n400 500 now\n500 600 sil\n"
        (tmp_path / "align" / f"{clip}.align").write_text(words, encoding="utf-8")
    sentences = grid_train_sentences(tmp_path)
    assert [(s.sentence_id, s.text) for s in sentences] == [
        ("grid-bbaf2n", "bin bbaf2n now"),
        ("grid-bbal7s", "bin bbal7s now"),
    ]
