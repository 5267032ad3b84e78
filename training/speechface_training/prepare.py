"""Prepare a folder of talking-face videos into a prepared dataset (format: `video/prepared_dataset.py`).

Every video is prepared on its own (`video/prepare_clip.py`) in a pool of worker processes; a file that cannot
be prepared becomes a failure with a code and a reason, and the rest of the folder carries on. Results are cached
per clip: a clip whose `clips/NAME.json` records the same settings hash and the same source size and mtime is
skipped, so an interrupted run resumes where it stopped. Failures are cached the same way (`retry_failed`
retries them). The manifest and README are rewritten from the per-clip records as the run goes and at its end.
"""

from __future__ import annotations

import csv
import hashlib
import json
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from speechface_training import __version__
from speechface_training.atomic import remove_partials, write_bytes_atomic, write_json_atomic, write_text_atomic
from speechface_training.engine import EngineSettings, run_tasks
from speechface_training.video.decode import VIDEO_EXTENSIONS, VideoFileError
from speechface_training.video.prepare_clip import PrepareSettings, prepare_clip
from speechface_training.video.prepared_dataset import FAPU_NAMES, FORMAT_NAME, FORMAT_VERSION

MANIFEST_EVERY_CLIPS = 50  # rewrite the manifest this often during a run, so others can read a partial set


class PrepareError(Exception):
    """The videos folder, split file or output folder is unusable."""


@dataclass(frozen=True)
class PrepareRun:
    manifest: dict
    prepared_now: int  # clips prepared by this run (not from the cache)
    cached: int  # clips and failures taken from the cache
    wall_time_s: float


def find_videos(videos_dir: Path) -> list[Path]:
    """Video files directly in `videos_dir`, sorted by name."""
    if not videos_dir.is_dir():
        raise PrepareError(f"--videos {videos_dir} is not a folder; give the folder that holds the video files")
    return sorted(p for p in videos_dir.iterdir() if p.is_file() and p.suffix.lower() in VIDEO_EXTENSIONS)


def read_split(path: Path) -> dict[str, str]:
    """A split file: TSV with a header `clip<TAB>split`, one clip name (no extension) per row."""
    with open(path, encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle, delimiter="\t"))
    if not rows or "clip" not in rows[0] or "split" not in rows[0]:
        raise PrepareError(f"split file {path} needs a header `clip<TAB>split` and one row per clip")
    return {row["clip"]: row["split"] for row in rows}


def default_split_file(videos_dir: Path) -> Path | None:
    """GRID's layout: split.tsv beside the clips folder (or inside it)."""
    for candidate in (videos_dir.parent / "split.tsv", videos_dir / "split.tsv"):
        if candidate.is_file():
            return candidate
    return None


def settings_hash(settings: PrepareSettings) -> str:
    text = json.dumps({"settings": settings.to_json(), "formatVersion": FORMAT_VERSION}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _cache_key(source: Path, hash_: str) -> dict:
    stat = source.stat()
    return {"settings_hash": hash_, "source_size": stat.st_size, "source_mtime_ns": stat.st_mtime_ns}


def _read_json(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _write_json(path: Path, value: dict) -> None:
    write_json_atomic(path, value)


def _prepared_files_load(out_dir: Path, record: dict) -> bool:
    """Whether a cached clip's npz and wav are whole: an entry that fails to load is prepared again, not trusted."""
    from speechface_training.video.prepared_dataset import load_prepared_clip

    try:
        clip = load_prepared_clip(out_dir / record["entry"]["npz"])
        samples, _ = clip.load_audio()
    except Exception:  # noqa: BLE001 - any failure to read means the entry is not usable
        return False
    return clip.faps.shape[0] == record["entry"]["frames"] and samples.shape[0] == record["entry"]["audio_samples"]


def _cached_record(out_dir: Path, name: str, key: dict, *, retry_failed: bool) -> dict | None:
    record = _read_json(out_dir / "clips" / f"{name}.json")
    if record and record.get("key") == key and _prepared_files_load(out_dir, record):
        return record
    record = _read_json(out_dir / "failures" / f"{name}.json")
    if record and record.get("key") == key and not retry_failed:
        return record
    return None


def _prepare_record(source: Path, out_dir: Path, name: str, settings: PrepareSettings, key: dict) -> dict:
    """Prepare one file into out_dir (clips/NAME.npz, audio/NAME.wav); its record, never raises."""
    try:
        entry = prepare_clip(source, out_dir, name, settings)
        return {"status": "ok", "key": key, "entry": entry}
    except VideoFileError as error:
        record = {"status": "failed", "key": key, "failure": {"source": source.name, "code": error.code}}
        record["failure"]["reason"] = error.reason
    except Exception as error:  # noqa: BLE001 - one bad file must not stop the folder; the reason is recorded
        record = {"status": "failed", "key": key, "failure": {"source": source.name, "code": "error"}}
        record["failure"]["reason"] = f"unexpected {type(error).__name__}: {error}"
    return record


def _store_record(out_dir: Path, name: str, record: dict, files: dict[str, bytes] | None = None) -> None:
    """Write a clip's record (and, from a detached task, its files first), each atomically; a failure removes
    what a clip of that name left before."""
    for relative, data in (files or {}).items():
        write_bytes_atomic(out_dir / relative, data)
    if record["status"] == "ok":
        (out_dir / "failures" / f"{name}.json").unlink(missing_ok=True)
        _write_json(out_dir / "clips" / f"{name}.json", record)
        return
    for leftover in (
        out_dir / "clips" / f"{name}.npz",
        out_dir / "clips" / f"{name}.json",
        out_dir / "audio" / f"{name}.wav",
    ):
        leftover.unlink(missing_ok=True)
    _write_json(out_dir / "failures" / f"{name}.json", record)


def _prepare_one(job: tuple[str, str, str, PrepareSettings, dict]) -> dict:
    """Worker (serial, processes): prepare one file and write its record; never raises."""
    source_text, out_text, name, settings, key = job
    out_dir = Path(out_text)
    started = time.perf_counter()
    record = _prepare_record(Path(source_text), out_dir, name, settings, key)
    _store_record(out_dir, name, record)
    record["seconds"] = time.perf_counter() - started
    return record


def _prepare_detached(job: tuple[str, str, str, PrepareSettings, dict]) -> tuple[dict, dict[str, bytes]]:
    """Task (ray): prepare one file into a scratch folder; (its record, {relative path: bytes} of its files) for
    the driver to write with `_store_record`. Never raises; writes nothing to the output folder."""
    source_text, _, name, settings, key = job
    started = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="speechface-prepare-") as scratch:
        record = _prepare_record(Path(source_text), Path(scratch), name, settings, key)
        files = {}
        if record["status"] == "ok":
            files = {relative: (Path(scratch) / relative).read_bytes() for relative in _record_files(record)}
    record["seconds"] = time.perf_counter() - started
    return record, files


def _record_files(record: dict) -> tuple[str, str]:
    """A prepared clip's files relative to the output folder, in the order the serial path writes them."""
    return record["entry"]["wav"], record["entry"]["npz"]


def _store_detached(out_dir: Path, result: tuple[dict, dict[str, bytes]]) -> dict:
    record, files = result
    seconds = record.pop("seconds")
    name = record["entry"]["name"] if record["status"] == "ok" else Path(record["failure"]["source"]).stem
    _store_record(out_dir, name, record, files)
    record["seconds"] = seconds
    return record


def build_manifest(
    records: dict[str, dict], order: list[str], split: dict[str, str] | None, settings: PrepareSettings, run: dict
) -> dict:
    clips, failures = [], []
    for name in order:
        record = records.get(name)
        if record is None:
            continue
        if record["status"] == "ok":
            clips.append({**record["entry"], "split": split.get(name) if split else None})
        else:
            failures.append(record["failure"])
    by_split: dict[str, int] = {}
    for clip in clips:
        by_split[str(clip["split"])] = by_split.get(str(clip["split"]), 0) + 1
    fapu_summary = {}
    for fapu_name in FAPU_NAMES:
        values = np.asarray([clip["fapu"][fapu_name] for clip in clips])
        if values.size:
            low, median, high = np.percentile(values, [5, 50, 95])
            fapu_summary[fapu_name] = {"p5_cm": low, "median_cm": median, "p95_cm": high}
    return {
        "format": FORMAT_NAME,
        "formatVersion": FORMAT_VERSION,
        "packageVersion": __version__,
        "settings": settings.to_json(),
        "settingsHash": settings_hash(settings),
        "fap_ids": list(settings.fap_ids),
        "fapu_names": list(FAPU_NAMES),
        "counts": {
            "clips": len(clips),
            "frames": sum(clip["frames"] for clip in clips),
            "valid_frames": sum(clip["valid_frames"] for clip in clips),
            "failures": len(failures),
            "by_split": by_split,
        },
        "fapu_across_clips": fapu_summary,
        "run": run,
        "clips": clips,
        "failures": failures,
    }


def readme_text(manifest: dict) -> str:
    counts = manifest["counts"]
    lines = [
        "# Prepared talking-face dataset",
        "",
        f"Written by `python -m speechface_training prepare` (speechface-training {manifest['packageVersion']}), "
        f"format `{manifest['format']}` version {manifest['formatVersion']}; the format is documented in "
        "`speechface_training/video/prepared_dataset.py`. Read it with "
        "`speechface_training.video.iter_prepared(this_folder, split=...)`.",
        "",
        "| what | count |",
        "| --- | --- |",
        f"| clips prepared | {counts['clips']} |",
        f"| frames | {counts['frames']} |",
        f"| frames with a tracked face (valid) | {counts['valid_frames']} |",
        f"| failures | {counts['failures']} |",
    ]
    lines += [f"| split `{name}` | {count} clips |" for name, count in sorted(counts["by_split"].items())]
    lines += [
        "",
        f"FAPs per frame: {manifest['fap_ids']} (FAP units; FAPU per clip, measured on its neutral face).",
        "",
        "- `manifest.json`: settings, counts, clips (frames, fps, FAPU, split), failures with reasons",
        "- `clips/NAME.npz`: faps, fap_ids, valid, confidence, frame_times_s, fapu, landmarks (cm, pose removed), ...",
        "- `audio/NAME.wav`: mono 16-bit PCM at the video's original audio rate",
    ]
    if manifest.get("fapu_across_clips"):
        lines += ["", "FAPU0 across clips (each measured on its clip's neutral face), cm:", ""]
        lines += ["| FAPU0 | 5th percentile | median | 95th percentile |", "| --- | --- | --- | --- |"]
        lines += [
            f"| {name} | {row['p5_cm']:.3f} | {row['median_cm']:.3f} | {row['p95_cm']:.3f} |"
            for name, row in manifest["fapu_across_clips"].items()
        ]
    runs = [*manifest.get("earlier_runs", []), manifest.get("run", {})]
    timed = [run for run in runs if run.get("frames_per_second")]
    if timed:
        run = timed[-1]
        lines += [
            "",
            f"Last run that prepared clips (started {run.get('started_utc')}): {run['prepared_now']} clips, "
            f"{run.get('frames_prepared_now', '?')} frames in {run['wall_time_s']:.0f} s wall time "
            f"({run['frames_per_second']:.1f} frames/s) with {run['workers']} worker(s).",
        ]
    if manifest["failures"]:
        lines += ["", "## Failures", ""]
        lines += [f"- `{f['source']}` ({f['code']}): {f['reason']}" for f in manifest["failures"]]
    return "\n".join(lines) + "\n"


def _earlier_runs(out_dir: Path, keep: int = 20) -> list[dict]:
    """The previous manifest's runs (most recent last), so a cached re-run does not erase the timing of the real one."""
    previous = _read_json(out_dir / "manifest.json") or {}
    runs = list(previous.get("earlier_runs", []))
    if previous.get("run") and previous["run"].get("frames_per_second") is not None:
        runs.append(previous["run"])
    return runs[-keep:]


def write_manifest(out_dir: Path, manifest: dict) -> None:
    _write_json(out_dir / "manifest.json", manifest)
    write_text_atomic(out_dir / "README.md", readme_text(manifest))


def prepare_folder(
    videos_dir: Path,
    out_dir: Path,
    *,
    workers: int = 1,
    split_file: Path | None = None,
    settings: PrepareSettings | None = None,
    retry_failed: bool = False,
    progress: bool = True,
    engine: EngineSettings | None = None,
) -> PrepareRun:
    """Prepare every video of `videos_dir` into `out_dir`; returns the manifest written.

    `engine` (default: serial, or a pool of `workers` processes) runs the clips; under Ray each task prepares
    into a scratch folder and this process writes its files and record, as the serial path does."""
    from speechface_training.progress import progress_bar, progress_write

    started = time.perf_counter()
    started_utc = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    settings = settings or PrepareSettings()
    if engine is None:
        engine = EngineSettings(kind="processes" if workers > 1 else "serial", workers=workers)
    videos = find_videos(videos_dir)
    if not videos:
        raise PrepareError(f"{videos_dir} holds no video files ({', '.join(VIDEO_EXTENSIONS)})")
    split_path = split_file or default_split_file(videos_dir)
    split = read_split(split_path) if split_path else None
    out_dir.mkdir(parents=True, exist_ok=True)
    for folder in (out_dir, out_dir / "clips", out_dir / "audio", out_dir / "failures"):
        if folder.is_dir():
            remove_partials(folder)  # what a run killed mid-write left behind
    hash_ = settings_hash(settings)

    records: dict[str, dict] = {}
    order: list[str] = []
    jobs = []
    seen: dict[str, Path] = {}
    for source in videos:
        name = source.stem
        if name in seen:
            failure = {
                "source": source.name,
                "code": "error",
                "reason": f"has the same name as {seen[name].name}; rename one (clips are keyed by name)",
            }
            records[source.name] = {"status": "failed", "failure": failure}
            order.append(source.name)
            continue
        seen[name] = source
        order.append(name)
        key = _cache_key(source, hash_)
        cached = _cached_record(out_dir, name, key, retry_failed=retry_failed)
        if cached is not None:
            records[name] = cached
        else:
            jobs.append((str(source), str(out_dir), name, settings, key))
    cached_count = len(records)

    def run_info(done: int) -> dict:
        elapsed = time.perf_counter() - started
        return {
            "started_utc": started_utc,
            "workers": workers,
            "engine": engine.describe(),
            "prepared_now": done,
            "cached": cached_count,
            "wall_time_s": elapsed,
        }

    done = 0
    with progress_bar(total=len(jobs), desc="prepare", unit="clip", enabled=progress and bool(jobs)) as bar:
        if engine.kind == "ray":
            results = (
                (index, _store_detached(out_dir, result))
                for index, result in run_tasks(_prepare_detached, jobs, engine=engine)
            )
        else:
            results = run_tasks(_prepare_one, jobs, engine=engine)
        try:
            for _, record in results:  # any order: the record names its own file
                name = Path(record.get("entry", {}).get("source") or record["failure"]["source"]).stem
                records[name] = record
                done += 1
                bar.update(1)
                if record["status"] == "failed":
                    progress_write(f"skipped {record['failure']['source']}: {record['failure']['reason']}")
                if done % MANIFEST_EVERY_CLIPS == 0:
                    write_manifest(out_dir, build_manifest(records, order, split, settings, run_info(done)))
        finally:
            results.close()
    run = run_info(done)
    prepared_now = sum(1 for job in jobs if records.get(job[2], {}).get("status") == "ok")
    run["prepared_now"] = prepared_now
    frames_now = sum(records[job[2]]["entry"]["frames"] for job in jobs if records[job[2]]["status"] == "ok")
    run["frames_prepared_now"] = frames_now
    run["frames_per_second"] = frames_now / run["wall_time_s"] if frames_now and run["wall_time_s"] > 0 else None
    manifest = build_manifest(records, order, split, settings, run)
    manifest["earlier_runs"] = _earlier_runs(out_dir)
    write_manifest(out_dir, manifest)
    return PrepareRun(manifest=manifest, prepared_now=prepared_now, cached=cached_count, wall_time_s=run["wall_time_s"])
