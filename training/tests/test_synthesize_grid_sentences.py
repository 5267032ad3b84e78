from speechface_training.commands.synthesize import grid_train_sentences, spread_sentences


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


def test_max_sentences_gives_each_voice_its_own_evenly_spaced_sentences():
    sentences = list(range(20))
    first, second = spread_sentences(sentences, 5, 0), spread_sentences(sentences, 5, 1)
    assert first == [0, 4, 8, 12, 16]
    assert second == [1, 5, 9, 13, 17]


def test_max_sentences_above_the_corpus_size_keeps_every_sentence():
    assert spread_sentences(list(range(4)), 10, 3) == [0, 1, 2, 3]
