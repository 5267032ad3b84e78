"""YIN F0 and voicing: hand cases (pure tones, silence, noise) and real speech against Praat and WORLD (pyworld).

Gross pitch error (GPE): the share of frames voiced by both trackers where |F0 − F0_ref| / F0_ref > 20 %.
Reference F0 is Praat's autocorrelation pitch (`Sound.to_pitch`, 5 ms step) and WORLD's Harvest, both asked for
the preset's F0 range, read at the centre of the span our F0 describes (half a period before the frame centre,
see pitch.py; a frame counts as reference-voiced when both neighbouring reference samples are voiced).
"""

import importlib.metadata
import io
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import parselmouth
import pytest

from speechface_training.features import preset_config, resample_to_rate
from speechface_training.features.energy import log_energy_db
from speechface_training.features.extractor import track_pitch
from speechface_training.features.framing import frame_signal
from speechface_training.features.pitch import f0_feature
from speechface_training.golden import load_speech_clip

GRID_DIR = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "grid-s1"


def import_pyworld():
    # pyworld 0.3.5 imports pkg_resources only for its version string; setuptools ≥ 81 no longer ships it
    try:
        import pkg_resources  # noqa: F401
    except ImportError:
        shim = types.ModuleType("pkg_resources")
        shim.get_distribution = lambda name: types.SimpleNamespace(version=importlib.metadata.version(name))
        sys.modules["pkg_resources"] = shim
    import pyworld

    return pyworld


def track(samples, config):
    window, hop = config.windowLengthSamples, config.hopLengthSamples
    energy_db = log_energy_db(frame_signal(samples, window, hop), floor_db=config.energy.floorDb)
    result = track_pitch(samples, energy_db, config)
    centres_s = (np.arange(energy_db.shape[0]) * hop + window / 2) / config.sampleRateHz
    return result, centres_s


def reference_at(times_s, reference_times_s, reference_f0_hz):
    f0 = np.interp(times_s, reference_times_s, reference_f0_hz)
    voiced = np.interp(times_s, reference_times_s, (reference_f0_hz > 0).astype(float)) > 0.999
    return f0, voiced


def compare_with_references(speech_16k, config, *, with_cents=False):
    """{reference: (gross errors, voicing agreements, frames voiced by both, frames)} for one clip at 16 kHz;
    with_cents: also {reference: |F0 difference| in cents on the frames voiced by both}."""
    samples = resample_to_rate(speech_16k, 16000.0, config.sampleRateHz)
    ours, centres_s = track(samples, config)
    pitch = parselmouth.Sound(speech_16k, 16000.0).to_pitch(
        time_step=0.005, pitch_floor=config.pitch.minHz, pitch_ceiling=config.pitch.maxHz
    )
    pyworld = import_pyworld()
    harvest_f0, harvest_times = pyworld.harvest(
        speech_16k, 16000, f0_floor=config.pitch.minHz, f0_ceil=config.pitch.maxHz, frame_period=5.0
    )
    results, cents = {}, {}
    for name, (times, f0) in {
        "praat": (pitch.xs(), pitch.selected_array["frequency"]),
        "harvest": (harvest_times, harvest_f0),
    }.items():
        # our F0 describes samples [start − τ*, end): its centre is half a period before the frame centre
        reference_f0, reference_voiced = reference_at(centres_s - 0.5 / ours.f0_hz, times, f0)
        both = ours.voiced & reference_voiced
        gross = np.abs(ours.f0_hz[both] / reference_f0[both] - 1.0) > 0.2
        results[name] = (gross.sum(), (ours.voiced == reference_voiced).sum(), both.sum(), len(centres_s))
        cents[name] = 1200.0 * np.abs(np.log2(ours.f0_hz[both] / reference_f0[both]))
    return results if not with_cents else (results, cents)


@pytest.mark.parametrize("preset", ["paper", "default"])
@pytest.mark.parametrize("frequency_hz", [85.0, 150.0, 220.0, 380.0])
def test_pure_tone_f0_is_found_within_half_a_percent(preset, frequency_hz):
    config = preset_config(preset)
    t = np.arange(int(config.sampleRateHz)) / config.sampleRateHz
    result, _ = track(0.3 * np.sin(2 * np.pi * frequency_hz * t + 0.4), config)
    settled = slice(3, None)  # the first frames' lags reach back into the zeros before the signal
    assert np.all(result.voiced[settled])
    np.testing.assert_allclose(result.f0_hz[settled], frequency_hz, rtol=5e-3)
    assert np.all(result.periodicity[settled] > 0.95)


def test_f0_feature_is_log2_octaves_above_the_reference_and_zero_when_unvoiced():
    config = preset_config("paper")
    t = np.arange(8040) / 8040.0
    tone = 0.3 * np.sin(2 * np.pi * 200.0 * t)
    result, _ = track(np.concatenate([np.zeros(4020), tone]), config)
    feature = f0_feature(result, config.pitch)
    assert np.all(feature[:30] == 0.0)
    np.testing.assert_allclose(feature[-20:], np.log2(200.0 / 50.0), atol=0.01)


@pytest.mark.parametrize("preset", ["paper", "default"])
def test_silence_is_unvoiced_with_zero_periodicity(preset):
    config = preset_config(preset)
    result, _ = track(np.zeros(int(config.sampleRateHz)), config)
    assert not result.voiced.any()
    assert np.all(result.periodicity == 0.0)
    assert np.all(np.isfinite(result.f0_hz))


@pytest.mark.parametrize("preset", ["paper", "default"])
def test_white_noise_is_almost_never_voiced(preset):
    config = preset_config(preset)
    noise = 0.1 * np.random.default_rng(7).standard_normal(int(2 * config.sampleRateHz))
    result, _ = track(noise, config)
    assert result.voiced.mean() < 0.02


@pytest.mark.parametrize("preset", ["paper", "default"])
def test_f0_on_the_fixture_speech_clip_agrees_with_praat_and_world(preset):
    speech, _ = load_speech_clip()
    results, cents = compare_with_references(speech, preset_config(preset), with_cents=True)
    assert np.median(cents["praat"]) < 15.0  # cents
    for name, (gross, _agree, both, _frames) in results.items():
        assert both > 50, name
        assert gross / both < 0.03, f"{name}: gross error rate {gross / both:.3f}"
    gross, agree, both, frames = results["praat"]
    assert agree / frames > 0.9, f"voicing agreement with Praat {agree / frames:.3f}"


def load_grid_audio(name):
    decoded = subprocess.run(
        ["ffmpeg", "-loglevel", "error", "-i", str(GRID_DIR / "clips" / f"{name}.mp4"), "-vn", "-ac", "1"]
        + ["-ar", "16000", "-f", "wav", "-"],
        capture_output=True,
        check=True,
    ).stdout
    import soundfile

    samples, _ = soundfile.read(io.BytesIO(decoded))
    return samples


@pytest.mark.skipif(not (GRID_DIR / "split.tsv").is_file(), reason=f"GRID s1 development copy not at {GRID_DIR}")
@pytest.mark.parametrize("preset", ["paper", "default"])
def test_f0_on_grid_test_split_clips_agrees_with_praat_and_world(preset):
    rows = [line.split("\t") for line in (GRID_DIR / "split.tsv").read_text().splitlines()[1:]]
    names = [name for name, split in rows if split == "test"][:10]  # 10 clips keep this under a minute
    totals = {"praat": np.zeros(4), "harvest": np.zeros(4)}
    cents = {"praat": [], "harvest": []}
    for name in names:
        results, clip_cents = compare_with_references(load_grid_audio(name), preset_config(preset), with_cents=True)
        for reference, figures in results.items():
            totals[reference] += figures
            cents[reference].append(clip_cents[reference])
    for reference, (gross, agree, both, frames) in totals.items():
        median_cents = float(np.median(np.concatenate(cents[reference])))
        print(f"{preset} vs {reference}: GPE {gross / both:.4f} on {both:.0f} frames, agreement {agree / frames:.3f},")
        print(f"  median |ΔF0| {median_cents:.1f} cents")
        assert gross / both < 0.03
        assert median_cents < 20.0
    gross, agree, both, frames = totals["praat"]
    assert agree / frames > 0.9
