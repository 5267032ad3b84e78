"""`prepare` on synthetic ffmpeg test videos (no faces), and the prepared-dataset reader's errors."""

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from speechface_training.cli import main
from speechface_training.prepare import PrepareError, find_videos, prepare_folder, read_split
from speechface_training.video import PreparedDatasetError, iter_prepared, read_manifest

needs_ffmpeg = pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="needs ffmpeg")


def _test_video(path: Path, *, audio: bool) -> None:
    inputs = ["-f", "lavfi", "-i", "testsrc=size=160x120:rate=25:duration=1"]
    if audio:
        inputs += ["-f", "lavfi", "-i", "sine=frequency=220:sample_rate=16000:duration=1"]
    subprocess.run(["ffmpeg", "-v", "error", "-nostdin", "-y", *inputs, "-pix_fmt", "yuv420p", str(path)], check=True)


@needs_ffmpeg
def test_a_folder_where_nothing_prepares_exits_one_and_lists_each_reason(tmp_path, capsys):
    videos = tmp_path / "videos"
    videos.mkdir()
    _test_video(videos / "pattern.mkv", audio=True)
    _test_video(videos / "mute.avi", audio=False)
    out = tmp_path / "out"
    assert main(["prepare", "--videos", str(videos), "--out", str(out), "--workers", "2", "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert "pattern.mkv (no_face)" in err and "mute.avi (no_audio)" in err
    manifest = read_manifest(out)
    assert manifest["counts"]["clips"] == 0 and manifest["counts"]["failures"] == 2
    assert (out / "failures" / "pattern.json").is_file() and not (out / "clips" / "pattern.npz").exists()


@needs_ffmpeg
def test_cached_failures_are_retried_only_when_asked(tmp_path):
    videos = tmp_path / "videos"
    videos.mkdir()
    _test_video(videos / "pattern.webm", audio=True)
    out = tmp_path / "out"
    assert prepare_folder(videos, out, progress=False).cached == 0
    assert prepare_folder(videos, out, progress=False).cached == 1
    assert prepare_folder(videos, out, progress=False, retry_failed=True).cached == 0


@needs_ffmpeg
def test_two_videos_with_one_name_are_a_failure_not_an_overwrite(tmp_path):
    videos = tmp_path / "videos"
    videos.mkdir()
    _test_video(videos / "take.mkv", audio=True)
    shutil.copy(videos / "take.mkv", videos / "take.mov")
    manifest = prepare_folder(videos, tmp_path / "out", progress=False).manifest
    reasons = {failure["source"]: failure["reason"] for failure in manifest["failures"]}
    assert "same name as take.mkv" in reasons["take.mov"]


def test_a_missing_or_empty_videos_folder_is_a_usage_error(tmp_path, capsys):
    assert main(["prepare", "--videos", str(tmp_path / "nowhere"), "--out", str(tmp_path / "out")]) == 2
    assert "is not a folder" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert main(["prepare", "--videos", str(tmp_path / "empty"), "--out", str(tmp_path / "out")]) == 2
    assert "holds no video files" in capsys.readouterr().err
    assert main(["prepare", "--videos", str(tmp_path), "--out", str(tmp_path / "o"), "--workers", "0"]) == 2


def test_only_video_extensions_are_picked_up(tmp_path):
    for name in ("a.MP4", "b.mpg", "c.txt", "d.wav"):
        (tmp_path / name).write_bytes(b"")
    assert [path.name for path in find_videos(tmp_path)] == ["a.MP4", "b.mpg"]


def test_a_split_file_needs_its_header(tmp_path):
    good = tmp_path / "split.tsv"
    good.write_text("clip\tsplit\nbbaf2n\ttrain\nbbaf3s\ttest\n")
    assert read_split(good) == {"bbaf2n": "train", "bbaf3s": "test"}
    bad = tmp_path / "bad.tsv"
    bad.write_text("bbaf2n train\n")
    with pytest.raises(PrepareError, match="header"):
        read_split(bad)


def test_the_reader_refuses_a_missing_folder_and_another_format_version(tmp_path):
    with pytest.raises(PreparedDatasetError, match="run `python -m speechface_training prepare"):
        read_manifest(tmp_path)
    (tmp_path / "manifest.json").write_text(json.dumps({"format": "speechface-prepared", "formatVersion": 99}))
    with pytest.raises(PreparedDatasetError, match="version 99"):
        read_manifest(tmp_path)


def test_asking_for_a_split_that_no_clip_has_names_the_splits_present(tmp_path):
    manifest = {"format": "speechface-prepared", "formatVersion": 1, "clips": [{"npz": "clips/a.npz", "split": "x"}]}
    (tmp_path / "manifest.json").write_text(json.dumps(manifest))
    with pytest.raises(PreparedDatasetError, match=r"splits present are \['x'\]"):
        list(iter_prepared(tmp_path, split="test"))
