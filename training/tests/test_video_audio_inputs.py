"""`prepare`'s audio path (video.decode.extract_audio) on odd audio tracks: NaN/Inf samples are a typed failure,
many channels and any rate give mono at the track's rate, and overshoot past full scale is clipped."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from speechface_training.video.decode import VideoFileError, extract_audio

pytestmark = pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="needs ffmpeg")


def _video_with_audio(path: Path, samples: np.ndarray, sample_rate_hz: int) -> Path:
    """A 1 s test-pattern video whose audio track is `samples` (N,) or (N, C), stored as 32-bit float PCM."""
    import soundfile

    wav = path.with_suffix(".source.wav")
    soundfile.write(str(wav), samples.astype(np.float32), sample_rate_hz, subtype="FLOAT")
    video = ["-f", "lavfi", "-i", "testsrc=size=64x64:rate=25:duration=1"]
    codecs = ["-c:v", "mpeg4", "-c:a", "pcm_f32le", "-shortest"]
    subprocess.run(["ffmpeg", "-v", "error", "-nostdin", "-y", *video, "-i", str(wav), *codecs, str(path)], check=True)
    return path


def _tone(sample_rate_hz: int, channels: int = 1) -> np.ndarray:
    t = np.arange(sample_rate_hz) / sample_rate_hz  # (N,) s
    mono = 0.3 * np.sin(2 * np.pi * 220 * t)
    return mono if channels == 1 else np.repeat(mono[:, None], channels, axis=1)  # (N,) or (N, C)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_audio_is_a_corrupt_file_naming_the_time(tmp_path, bad):
    samples = _tone(16000)
    samples[8000:8100] = bad
    video = _video_with_audio(tmp_path / "bad.mkv", samples, 16000)
    with pytest.raises(VideoFileError) as caught:
        extract_audio(video, tmp_path / "audio" / "bad.wav")
    assert caught.value.code == "corrupt"
    assert "100 NaN/Inf samples, the first at 0.500 s" in caught.value.reason
    assert not (tmp_path / "audio" / "bad.wav").exists()
    assert not list((tmp_path / "audio").glob("*.partial.wav"))


@pytest.mark.parametrize(("sample_rate_hz", "channels"), [(8000, 1), (16000, 2), (44100, 6), (96000, 8)])
def test_any_rate_and_channel_count_gives_mono_at_the_tracks_rate(tmp_path, sample_rate_hz, channels):
    video = _video_with_audio(tmp_path / "clip.mkv", _tone(sample_rate_hz, channels), sample_rate_hz)
    samples, rate = extract_audio(video, tmp_path / "audio" / "clip.wav")
    assert rate == sample_rate_hz
    assert samples.ndim == 1 and abs(samples.size - sample_rate_hz) <= 1
    assert np.all(np.isfinite(samples))
    # The mixdown of identical channels is the tone itself (to 16-bit PCM and ffmpeg's downmix gain).
    assert 0.2 < np.max(np.abs(samples)) <= 0.31


def test_float_audio_past_full_scale_is_clipped_to_it(tmp_path):
    video = _video_with_audio(tmp_path / "loud.mkv", 3.5 * _tone(16000) / 0.3, 16000)
    samples, _ = extract_audio(video, tmp_path / "audio" / "loud.wav")
    assert np.max(np.abs(samples)) <= 1.0
    assert np.mean(np.abs(samples) > 0.99) > 0.5  # hard-clipped, and finite
