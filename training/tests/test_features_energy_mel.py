import librosa
import numpy as np
import pytest

from speechface_training.features import preset_config
from speechface_training.features.energy import log_energy_db
from speechface_training.features.framing import frame_signal, hamming_window, pre_emphasize
from speechface_training.features.mel import hz_to_mel, log_mel_db, mel_filterbank, mel_to_hz
from speechface_training.features.spectrum import bin_frequencies_hz, power_spectrum


@pytest.mark.parametrize("amplitude", [1.0, 0.5, 0.01])
def test_energy_of_a_sine_over_whole_periods_is_its_rms_in_dbfs(amplitude):
    frequency_hz = 8040.0 / 156 * 4  # exactly 4 periods per 156-sample frame
    t = np.arange(8040) / 8040.0
    frames = frame_signal(amplitude * np.sin(2 * np.pi * frequency_hz * t + 1.0), 156, 90)
    expected_db = 20 * np.log10(amplitude) - 10 * np.log10(2.0)  # −3.01 dB for a full-scale sine
    np.testing.assert_allclose(log_energy_db(frames, floor_db=-100.0), expected_db, atol=1e-9)


def test_energy_of_silence_is_the_floor_not_minus_infinity():
    assert np.all(log_energy_db(np.zeros((4, 156)), floor_db=-100.0) == -100.0)


def test_mel_filterbank_equals_librosa_htk_unnormalised():
    mel = preset_config("default").mel
    ours = mel_filterbank(mel, fft_size=512, sample_rate_hz=16000.0)
    theirs = librosa.filters.mel(sr=16000, n_fft=512, n_mels=24, fmin=60.0, fmax=7600.0, htk=True, norm=None)
    np.testing.assert_allclose(ours, theirs, atol=1e-6)  # librosa builds its filters in float32


def test_mel_scale_round_trips_and_is_htk():
    assert hz_to_mel(700.0) == pytest.approx(2595.0 * np.log10(2.0))
    frequencies_hz = np.linspace(0, 8000, 50)
    np.testing.assert_allclose(mel_to_hz(hz_to_mel(frequencies_hz)), frequencies_hz, atol=1e-9)


def test_power_spectrum_of_white_noise_averages_its_variance_in_every_bin():
    window = hamming_window(400)
    noise = 0.1 * np.random.default_rng(0).standard_normal(400 * 2000)
    power = power_spectrum(frame_signal(noise, 400, 400) * window, 512, window)  # (2000, 257)
    np.testing.assert_allclose(power[:, 5:-5].mean(axis=0), 0.01, rtol=0.1)


def test_power_spectrum_peaks_at_a_tone_bin():
    window = hamming_window(400)
    t = np.arange(16000) / 16000.0
    power = power_spectrum(frame_signal(np.sin(2 * np.pi * 1000.0 * t), 400, 160) * window, 512, window)
    assert np.all(bin_frequencies_hz(512, 16000.0)[np.argmax(power, axis=1)] == 1000.0)


def test_log_mel_of_a_tone_is_loudest_in_the_band_around_it_and_silence_is_the_floor():
    config = preset_config("default")
    window = hamming_window(400)
    t = np.arange(16000) / 16000.0
    frames = frame_signal(pre_emphasize(0.5 * np.sin(2 * np.pi * 1000.0 * t), 0.97), 400, 160) * window
    bands_db = log_mel_db(power_spectrum(frames, 512, window), config.mel, fft_size=512, sample_rate_hz=16000.0)
    centres_hz = mel_to_hz(np.linspace(hz_to_mel(60.0), hz_to_mel(7600.0), 26))[1:-1]
    loudest = np.argmax(bands_db, axis=1)
    assert np.all(np.abs(centres_hz[loudest] - 1000.0) < 150.0)
    silent = log_mel_db(np.zeros((2, 257)), config.mel, fft_size=512, sample_rate_hz=16000.0)
    assert np.all(silent == -100.0)
