"""Decode a video file's frames and audio with ffmpeg/ffprobe, and refuse files we cannot use.

Every problem is a `VideoFileError` with a `code` from `prepared_dataset.FAILURE_CODES` and a reason that names
the file and says what to do. Frame times come from the decoded frames' own timestamps, shifted onto the audio's
clock (t = 0 is the first audio sample written to the wav), so lips and sound stay in sync whatever the
container's start times are.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np

VIDEO_EXTENSIONS: tuple[str, ...] = (".mp4", ".webm", ".mkv", ".mpg", ".mpeg", ".avi", ".mov")

# A frame interval more than this fraction away from the median interval makes the video variable-frame-rate.
# 25 %: well above timestamp rounding (1 tick in 1/12800 s) and the jitter of remuxed MPEG-1, well below one
# dropped frame (+100 %).
VFR_INTERVAL_TOLERANCE = 0.25


class VideoFileError(Exception):
    """A video file that cannot be prepared; `code` is one of prepared_dataset.FAILURE_CODES."""

    def __init__(self, path: Path | str, code: str, reason: str) -> None:
        super().__init__(f"{path}: {reason}")
        self.path = str(path)
        self.code = code
        self.reason = reason


@dataclass(frozen=True)
class VideoProbe:
    """What ffprobe says about a file's first video and audio streams."""

    width: int  # pixels
    height: int  # pixels
    fps: float  # nominal frame rate, Hz
    frame_times_s: np.ndarray  # (T,) float64 presentation times of the frames, s, on the audio clock
    audio_sample_rate_hz: int
    audio_channels: int
    audio_start_s: float  # the audio stream's start time on the container clock, s


def _ffmpeg_message(stderr: bytes) -> str:
    """ffmpeg's error lines without their `[demuxer @ 0x55d0…]` prefixes (a memory address differs every run)."""
    return re.sub(r"\[[^\]]* @ 0x[0-9a-fA-F]+\] ", "", stderr.decode("utf-8", "replace")).strip()


def _require_tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        raise RuntimeError(f"{name} is not installed; install ffmpeg (Debian: apt-get install ffmpeg)")
    return path


def _run(command: list[str], *, path: Path, what: str) -> subprocess.CompletedProcess:
    result = subprocess.run(command, capture_output=True, check=False)
    if result.returncode != 0:
        message = _ffmpeg_message(result.stderr).splitlines()
        detail = message[-1] if message else f"exit status {result.returncode}"
        raise VideoFileError(path, "corrupt", f"{what} failed ({detail}); the file is damaged or not a video")
    return result


def _parse_rate(text: str) -> float:
    numerator, _, denominator = text.partition("/")
    return float(numerator) / float(denominator or 1) if float(denominator or 1) else 0.0


def probe_video(path: Path) -> VideoProbe:
    """Read stream info and every video frame's timestamp; raise VideoFileError for unusable files."""
    ffprobe = _require_tool("ffprobe")
    result = _run(
        [ffprobe, "-v", "error", "-show_streams", "-show_format", "-of", "json", str(path)],
        path=path,
        what="ffprobe",
    )
    info = json.loads(result.stdout or b"{}")
    streams = info.get("streams", [])
    video = next((s for s in streams if s.get("codec_type") == "video"), None)
    audio = next((s for s in streams if s.get("codec_type") == "audio"), None)
    if video is None:
        raise VideoFileError(path, "no_video", "has no video stream (audio only?); give a file with a face video track")
    if audio is None:
        raise VideoFileError(
            path, "no_audio", "has no audio stream; the speech→face model needs the speech, so give a video with sound"
        )
    # Timestamps of the decoded frames (decoding, not packets: B-frames reorder packets, and damage shows here).
    frames = _run(
        [
            ffprobe,
            "-v",
            "error",
            "-select_streams",
            "v:0",
            "-show_entries",
            "frame=best_effort_timestamp_time",
            "-of",
            "csv=p=0",
            str(path),
        ],
        path=path,
        what="ffprobe frame scan",
    )
    errors = _ffmpeg_message(frames.stderr)
    if errors:
        raise VideoFileError(path, "corrupt", f"is damaged: {errors.splitlines()[0]}; re-encode or replace the file")
    times = [float(line.split(",")[0]) for line in frames.stdout.decode().split() if line and line != "N/A"]
    frame_times_s = np.asarray(times, dtype=np.float64)  # (T,)
    if frame_times_s.size < 2:
        raise VideoFileError(path, "too_few_frames", f"has {frame_times_s.size} video frame(s); need at least 2")
    intervals_s = np.diff(frame_times_s)  # (T-1,)
    median_interval_s = float(np.median(intervals_s))
    if median_interval_s <= 0 or np.any(
        np.abs(intervals_s - median_interval_s) > VFR_INTERVAL_TOLERANCE * median_interval_s
    ):
        spread = f"{intervals_s.min() * 1000:.1f}–{intervals_s.max() * 1000:.1f} ms"
        raise VideoFileError(
            path,
            "variable_frame_rate",
            f"has a variable frame rate (frame intervals {spread}); convert it to a constant rate, e.g. "
            f"`ffmpeg -i IN -vf fps=25 -c:a copy OUT`",
        )
    # The container's nominal rate when the timestamps agree with it (25.0, not 24.99999), else the measured one.
    nominal_fps = _parse_rate(video.get("avg_frame_rate", "0/1"))
    fps = nominal_fps if abs(nominal_fps * median_interval_s - 1.0) < 0.01 else 1.0 / median_interval_s
    audio_start_s = float(audio.get("start_time", 0.0) or 0.0)
    return VideoProbe(
        width=int(video["width"]),
        height=int(video["height"]),
        fps=fps,
        frame_times_s=frame_times_s - audio_start_s,
        audio_sample_rate_hz=int(audio["sample_rate"]),
        audio_channels=int(audio.get("channels", 1)),
        audio_start_s=audio_start_s,
    )


def decode_frames(path: Path, probe: VideoProbe) -> np.ndarray:
    """All video frames as uint8 RGB (T, height, width, 3), exactly one per timestamp of `probe`."""
    ffmpeg = _require_tool("ffmpeg")
    result = _run(
        [
            ffmpeg,
            "-v",
            "error",
            "-nostdin",
            "-i",
            str(path),
            "-map",
            "0:v:0",
            "-fps_mode",
            "passthrough",  # one output frame per decoded frame: no duplicates, no drops
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-",
        ],
        path=path,
        what="ffmpeg video decode",
    )
    frame_bytes = probe.width * probe.height * 3
    count = len(result.stdout) // frame_bytes
    if count != probe.frame_times_s.size or len(result.stdout) % frame_bytes:
        raise VideoFileError(
            path,
            "corrupt",
            f"decoded {count} frames but its timestamps list {probe.frame_times_s.size}; the file is damaged",
        )
    return np.frombuffer(result.stdout, dtype=np.uint8).reshape(count, probe.height, probe.width, 3)


def extract_audio(path: Path, wav_path: Path) -> tuple[np.ndarray, int]:
    """Write the first audio stream as mono 16-bit PCM at its original rate; return float32 (N,) and the rate."""
    import soundfile

    from speechface_training.atomic import PARTIAL_SUFFIX, replace_atomic

    ffmpeg = _require_tool("ffmpeg")
    wav_path.parent.mkdir(parents=True, exist_ok=True)
    partial = wav_path.with_name(f".{wav_path.name}.ffmpeg{PARTIAL_SUFFIX}")  # cleared by remove_partials if left
    _run(
        [ffmpeg, "-v", "error", "-nostdin", "-y", "-i", str(path), "-map", "0:a:0", "-ac", "1"]
        + ["-c:a", "pcm_s16le", "-f", "wav", str(partial)],
        path=path,
        what="ffmpeg audio decode",
    )
    samples, sample_rate_hz = soundfile.read(str(partial), dtype="float32", always_2d=False)
    if samples.size == 0:
        partial.unlink(missing_ok=True)
        raise VideoFileError(path, "no_audio", "has an audio stream with no samples; give a video with sound")
    try:
        _check_audio_finite(ffmpeg, path, int(sample_rate_hz))
    except VideoFileError:
        partial.unlink(missing_ok=True)
        raise
    replace_atomic(partial, wav_path)
    return samples, int(sample_rate_hz)


def _check_audio_finite(ffmpeg: str, path: Path, sample_rate_hz: int, *, block_bytes: int = 1 << 20) -> None:
    """Raise VideoFileError("corrupt") if the decoded float audio holds NaN/Inf, which 16-bit PCM cannot hold.

    ffmpeg turns NaN and +Inf into -32768 when it writes 16-bit PCM: a full-scale click in the training audio,
    not an error. The float decode is read in blocks (bounded memory for long videos).
    """
    command = [ffmpeg, "-v", "error", "-nostdin", "-i", str(path), "-map", "0:a:0", "-ac", "1", "-f", "f32le", "-"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    assert process.stdout is not None
    seen = 0
    first_bad: int | None = None
    bad_count = 0
    carry = b""
    while block := process.stdout.read(block_bytes):
        block = carry + block
        whole = len(block) - len(block) % 4
        carry = block[whole:]
        values = np.frombuffer(block[:whole], dtype="<f4")  # (n,) float32
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size and first_bad is None:
            first_bad = seen + int(bad[0])
        bad_count += int(bad.size)
        seen += values.size
    process.wait()
    if first_bad is not None:
        raise VideoFileError(
            path,
            "corrupt",
            f"its audio has {bad_count} NaN/Inf samples, the first at {first_bad / sample_rate_hz:.3f} s; "
            "the audio track is damaged: re-encode it from a clean source",
        )
