"""`prepare` on a folder of one real GRID clip and broken files made here: it keeps going, reports each, resumes.

Data: the committed fixture `tests/fixtures/grid-s1-bbaf2n.mp4` (GRID s1, CC BY 4.0, see fixtures/README.md), so
the test needs no development copy. Broken files: a truncated mp4, a text file named .mp4, an empty file and an
audio-only mp4 (the clip's own sound, made with ffmpeg, which `prepare` itself needs).
"""

import contextlib
import io
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from speechface_training.cli import main
from speechface_training.prepare import prepare_folder
from speechface_training.video import load_prepared_clip, read_manifest

CLIP = Path(__file__).parent / "fixtures" / "grid-s1-bbaf2n.mp4"
BROKEN = {  # file → the failure code prepare must give it
    "truncated.mp4": "corrupt",
    "notes.mp4": "corrupt",
    "empty.mp4": "corrupt",
    "audio_only.mp4": "no_video",
}


def _videos_folder(folder: Path) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(CLIP, folder / "good.mp4")
    (folder / "truncated.mp4").write_bytes(CLIP.read_bytes()[: CLIP.stat().st_size // 2])
    (folder / "notes.mp4").write_text("these are notes, not a video\n", encoding="utf-8")
    (folder / "empty.mp4").write_bytes(b"")
    subprocess.run(
        [
            "ffmpeg",
            "-v",
            "error",
            "-nostdin",
            "-y",
            "-i",
            str(CLIP),
            "-vn",
            "-c:a",
            "copy",
            str(folder / "audio_only.mp4"),
        ],
        check=True,
    )
    return folder


@pytest.fixture(scope="module")
def clean_run(tmp_path_factory) -> tuple[Path, Path, int, str]:
    """One uninterrupted run through the command line: videos folder, output folder, exit status, stderr."""
    root = tmp_path_factory.mktemp("clean")
    videos = _videos_folder(root / "videos")
    out = root / "prepared"
    errors = io.StringIO()
    with contextlib.redirect_stderr(errors):
        status = main(["prepare", "--videos", str(videos), "--out", str(out), "--no-progress"])
    return videos, out, status, errors.getvalue()


def _clip_arrays(out: Path) -> dict[str, np.ndarray]:
    with np.load(out / "clips" / "good.npz", allow_pickle=False) as data:
        return {key: data[key] for key in data.files}


def _assert_same_result(out: Path, clean_out: Path) -> None:
    """The resumed folder holds what the clean run wrote: same clips, failures, counts, arrays and audio."""
    manifest, clean = read_manifest(out), read_manifest(clean_out)
    for key in ("clips", "failures", "counts", "settingsHash"):
        assert manifest[key] == clean[key], key
    arrays, clean_arrays = _clip_arrays(out), _clip_arrays(clean_out)
    assert arrays.keys() == clean_arrays.keys()
    for key, values in clean_arrays.items():
        np.testing.assert_array_equal(arrays[key], values, err_msg=key)
    assert (out / "audio" / "good.wav").read_bytes() == (clean_out / "audio" / "good.wav").read_bytes()
    assert not list(out.rglob("*.partial")), "no temporary file is left behind"


def test_each_broken_file_is_reported_with_its_code_and_the_good_clip_prepares(clean_run):
    _, out, status, errors = clean_run
    manifest = read_manifest(out)
    assert {failure["source"]: failure["code"] for failure in manifest["failures"]} == BROKEN
    assert [clip["name"] for clip in manifest["clips"]] == ["good"]
    assert manifest["counts"]["clips"] == 1 and manifest["counts"]["failures"] == 4
    assert load_prepared_clip(out / "clips" / "good.npz").valid.sum() == 75  # every frame of the real face tracked
    for failure in manifest["failures"]:
        assert len(failure["reason"]) > 20, failure  # a sentence saying what is wrong and what to do


def test_the_exit_status_and_the_summary_say_that_files_failed(clean_run):
    _, out, status, errors = clean_run
    assert status == 1  # some files failed; 0 only when every file prepared
    assert "4 of 5 files failed" in errors
    for source, code in BROKEN.items():
        assert f"failed {source} ({code}):" in errors


def test_the_prepared_folders_readme_lists_every_failure(clean_run):
    _, out, _, _ = clean_run
    readme = (out / "README.md").read_text(encoding="utf-8")
    assert "| failures | 4 |" in readme and "## Failures" in readme
    for source, code in BROKEN.items():
        assert f"- `{source}` ({code}): " in readme


def test_a_run_killed_while_writing_a_clip_resumes_to_the_clean_result(clean_run, tmp_path, monkeypatch):
    videos, clean_out, _, _ = clean_run
    out = tmp_path / "prepared"
    real_savez = np.savez_compressed

    def killed_halfway(handle, **arrays):  # writes part of the archive, then the process is interrupted
        real_savez(handle, **arrays)
        handle.seek(handle.tell() // 2)
        handle.truncate()
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savez_compressed", killed_halfway)
    with pytest.raises(KeyboardInterrupt):
        prepare_folder(videos, out, progress=False)
    assert not (out / "clips" / "good.npz").exists(), "a half-written clip never takes the final name"
    assert not list(out.rglob("*.partial"))
    monkeypatch.setattr(np, "savez_compressed", real_savez)

    run = prepare_folder(videos, out, progress=False)
    assert run.prepared_now == 1
    _assert_same_result(out, clean_out)


def test_a_truncated_clip_and_a_leftover_temporary_file_are_prepared_again_not_trusted(clean_run, tmp_path):
    videos, clean_out, _, _ = clean_run
    out = tmp_path / "prepared"
    shutil.copytree(clean_out, out)
    npz = out / "clips" / "good.npz"
    npz.write_bytes(npz.read_bytes()[: npz.stat().st_size // 3])  # as an older, non-atomic writer could leave it
    leftover = out / "clips" / ".good.npz.x1y2.partial"
    leftover.write_bytes(b"half an archive")
    ffmpeg_leftover = out / "audio" / ".good.wav.ffmpeg.partial"  # a killed ffmpeg's half-written wav
    ffmpeg_leftover.write_bytes(b"RIFF")

    run = prepare_folder(videos, out, progress=False)
    assert run.prepared_now == 1 and run.cached == 4  # the clip again; the 4 cached failures stay cached
    assert not leftover.exists() and not ffmpeg_leftover.exists()
    _assert_same_result(out, clean_out)
