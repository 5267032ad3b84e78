"""`prepare` on small files made with ffmpeg from one GRID s1 clip (needs the development copy of GRID s1)."""

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from speechface_training.cli import main
from speechface_training.prepare import prepare_folder
from speechface_training.video import iter_prepared, load_prepared_clip, read_manifest

GRID = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "grid-s1"
CLIP = GRID / "clips" / "bbaf2n.mp4"  # "bin blue at f two now", blinks at frames 43 and 51
OTHER_CLIP = GRID / "clips" / "bbaf3s.mp4"

pytestmark = [
    pytest.mark.skipif(not CLIP.is_file(), reason=f"needs the GRID s1 development copy at {GRID}"),
    pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="needs ffmpeg"),
]


def _ffmpeg(*args: str) -> None:
    subprocess.run(["ffmpeg", "-v", "error", "-nostdin", "-y", *args], check=True)


@pytest.fixture(scope="module")
def prepared(tmp_path_factory) -> tuple[Path, Path, dict]:
    videos = tmp_path_factory.mktemp("videos")
    shutil.copy(CLIP, videos / "good.mp4")
    _ffmpeg("-i", str(CLIP), "-an", "-c:v", "copy", str(videos / "silent_film.mp4"))
    _ffmpeg("-i", str(CLIP), "-vf", "drawbox=c=black:t=fill", "-c:a", "copy", str(videos / "black.mp4"))
    _ffmpeg(
        "-i", str(CLIP), "-i", str(OTHER_CLIP), "-filter_complex", "[0:v][1:v]hstack", "-map", "0:a",
        str(videos / "two_faces.mp4"),
    )  # fmt: skip
    # Every frame for 1.2 s, then every third: frame intervals of 40 and 120 ms.
    _ffmpeg(
        "-i", str(CLIP), "-vf", r"select='lt(n\,30)+not(mod(n\,3))'", "-fps_mode", "vfr", "-c:a", "copy",
        str(videos / "variable_rate.mp4"),
    )  # fmt: skip
    (videos / "truncated.mp4").write_bytes(CLIP.read_bytes()[:40000])
    (videos / "notes.txt").write_text("not a video")
    split = videos / "split.tsv"
    split.write_text("clip\tsplit\ngood\ttest\n")
    out = tmp_path_factory.mktemp("prepared")
    run = prepare_folder(videos, out, workers=1, progress=False)
    return videos, out, run.manifest


def _failure_codes(manifest: dict) -> dict[str, str]:
    return {failure["source"]: failure["code"] for failure in manifest["failures"]}


def test_each_bad_file_fails_with_its_own_reason_and_the_good_one_prepares(prepared):
    _, _, manifest = prepared
    assert _failure_codes(manifest) == {
        "silent_film.mp4": "no_audio",
        "black.mp4": "no_face",
        "two_faces.mp4": "several_faces",
        "variable_rate.mp4": "variable_frame_rate",
        "truncated.mp4": "corrupt",
    }
    assert [clip["name"] for clip in manifest["clips"]] == ["good"]
    assert manifest["counts"] == {
        "clips": 1,
        "frames": 75,
        "valid_frames": 75,
        "failures": 5,
        "by_split": {"test": 1},
    }
    for failure in manifest["failures"]:
        assert len(failure["reason"]) > 20  # a sentence saying what is wrong and what to do


def test_the_readme_and_manifest_describe_the_folder(prepared):
    _, out, manifest = prepared
    assert read_manifest(out) == json.loads((out / "manifest.json").read_text())
    readme = (out / "README.md").read_text()
    assert "| clips prepared | 1 |" in readme and "two_faces.mp4" in readme
    assert manifest["settings"]["drop_jaw_adjacent_rigid_landmarks"] is True


def test_the_prepared_clip_has_the_documented_arrays_and_audio(prepared):
    _, out, manifest = prepared
    clip = load_prepared_clip(out / "clips" / "good.npz")
    frames = 75
    assert clip.faps.shape == (frames, len(manifest["fap_ids"])) and clip.faps.dtype == np.float32
    assert clip.landmarks.shape == (frames, 478, 3) and clip.landmarks.dtype == np.float16
    assert clip.valid.all() and np.isfinite(clip.faps).all()
    assert ((clip.confidence > 0) & (clip.confidence <= 1)).all()
    assert clip.fps == pytest.approx(25.0)
    np.testing.assert_allclose(np.diff(clip.frame_times_s), 0.04, atol=1e-6)
    assert abs(clip.frame_times_s[0]) < 0.05
    samples, rate_hz = clip.load_audio()
    assert rate_hz == 44100 and samples.ndim == 1
    assert samples.size / rate_hz == pytest.approx(3.0, abs=0.05)
    # Pose removed into the canonical face's cm: eye spacing and mouth width of a real adult face.
    assert 5.0 < clip.fapu["ES0"] < 7.5 and 3.5 < clip.fapu["MW0"] < 6.5 and 0.3 < clip.fapu["IRISD0"] < 1.5
    assert [c.name for c in iter_prepared(out, split="test")] == ["good"]


def _frames_of_words(align: Path, frame_times_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    speech = np.zeros(frame_times_s.size, dtype=bool)
    for line in align.read_text().splitlines():
        start, end, word = line.split()
        if word != "sil":
            speech |= (frame_times_s >= int(start) / 25000) & (frame_times_s < int(end) / 25000)
    return speech, ~speech


def test_the_jaw_opens_and_the_lower_lip_drops_during_the_words_not_in_the_silence(prepared):
    _, out, _ = prepared
    clip = load_prepared_clip(out / "clips" / "good.npz")
    speech, silence = _frames_of_words(GRID / "align" / "bbaf2n.align", clip.frame_times_s)
    jaw, lower_lip = clip.fap_column(3), clip.fap_column(5)
    assert jaw[speech].mean() > 50 > jaw[silence].mean()  # FAP3 > 0 when the mouth opens
    assert lower_lip[speech].mean() < -50 < lower_lip[silence].mean()  # the lower lip goes down (FAP5 < 0)
    assert clip.fap_column(52)[speech].mean() < 0  # the outer lower lip follows


def test_the_blinks_seen_in_the_video_close_both_upper_lids(prepared):
    _, out, _ = prepared
    clip = load_prepared_clip(out / "clips" / "good.npz")
    closed_frames, open_frames = [43, 51], [38, 39, 40, 41]  # read off the video's frames by eye
    for fap in (19, 20):  # close_t_l_eyelid, close_t_r_eyelid: + = down
        assert (clip.fap_column(fap)[closed_frames] > 500).all()
        assert (clip.fap_column(fap)[open_frames] < 250).all()


def test_a_second_run_takes_everything_from_the_cache(prepared):
    videos, out, manifest = prepared
    npz = out / "clips" / "good.npz"
    before = npz.stat().st_mtime_ns
    again = prepare_folder(videos, out, workers=1, progress=False)
    assert again.prepared_now == 0 and again.cached == 6
    assert npz.stat().st_mtime_ns == before
    assert again.manifest["counts"] == manifest["counts"]


def test_the_command_exits_one_when_any_file_failed_and_still_prepares_the_rest(prepared, capsys):
    videos, out, _ = prepared
    assert main(["prepare", "--videos", str(videos), "--out", str(out), "--no-progress"]) == 1
    captured = capsys.readouterr()
    assert "prepared 1 clips" in captured.out and "truncated.mp4 (corrupt)" in captured.err
    assert "5 of 6 files failed" in captured.err
