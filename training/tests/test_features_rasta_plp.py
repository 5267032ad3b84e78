"""RASTA-PLP against spafe where spafe computes the same thing, and against hand-derived cases.

spafe's `rplp()` itself is not a usable reference (spafe 0.3.x applies the equal-loudness formula to the band
*values* instead of the band frequencies, filters RASTA along the band axis of a (frames, bands) array, and takes
|IFFT| of the compressed bands as the autocorrelation), so its stages are compared one by one instead: the Bark
scale, the critical-band curve and the RASTA filter.
"""

import numpy as np
from scipy.signal import lfilter, lfilter_zi
from spafe.fbanks.bark_fbanks import Fm as spafe_critical_band
from spafe.utils.converters import hz2bark as spafe_hz2bark
from spafe.utils.filters import rasta_filter as spafe_rasta_filter

from speechface_training.features import preset_config
from speechface_training.features.framing import frame_signal, hamming_window
from speechface_training.features.rasta_plp import (
    bands_to_autocorrelation,
    bark_filterbank,
    critical_band_curve,
    equal_loudness,
    hz_to_bark,
    rasta_filter,
    rasta_plp_cepstra,
)
from speechface_training.features.spectrum import power_spectrum
from speechface_training.golden import golden_signal

PLP = preset_config("default").rastaPlp


def random_log_bands(frames=300, bands=21, seed=0):
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.standard_normal((frames, bands)), axis=0) * 0.3 - 5.0  # wandering log energies


def test_bark_scale_is_spafe_wang_conversion():
    frequencies_hz = np.linspace(0, 8000, 101)
    np.testing.assert_allclose(hz_to_bark(frequencies_hz), [spafe_hz2bark(f, "Wang") for f in frequencies_hz])


def test_critical_band_curve_is_spafe_hermansky_curve():
    offsets = np.linspace(-3, 4, 1401)
    np.testing.assert_allclose(critical_band_curve(offsets), [spafe_critical_band(d, 0.0) for d in offsets])


def test_filterbank_band_centres_have_unit_weight_and_bands_cover_the_spectrum():
    filterbank = bark_filterbank(PLP, fft_size=512, sample_rate_hz=16000.0)  # (21, 257)
    assert filterbank.shape == (21, 257)
    assert np.all(filterbank.max(axis=1) > 0.9)
    assert np.all(filterbank.sum(axis=0) > 0.5)  # every bin reaches some band


def test_rasta_filter_equals_scipy_lfilter_started_in_steady_state():
    log_bands = random_log_bands()
    ours, _ = rasta_filter(log_bands, PLP)
    numerator, denominator = np.array(PLP.rastaNumerator), np.array([1.0, -PLP.rastaPole])
    initial = lfilter_zi(numerator, denominator)[:, None] * log_bands[0][None, :]
    expected, _ = lfilter(numerator, denominator, log_bands, axis=0, zi=initial)
    np.testing.assert_allclose(ours, expected, atol=1e-12)
    assert np.all(np.abs(ours[0]) < 1e-12)  # the documented initial rule: constant past, output 0


def test_rasta_filter_converges_to_spafe_rastamat_filter_after_its_start_up():
    # spafe (like rastamat) zeroes the first 4 outputs and starts the IIR from the FIR state; the difference to
    # our steady-state start decays as pole^t
    log_bands = random_log_bands()
    ours, _ = rasta_filter(log_bands, PLP)
    theirs = spafe_rasta_filter(log_bands.T).T
    difference = np.max(np.abs(ours - theirs), axis=1)  # (frames,)
    assert difference[4] > 1e-3  # they do differ at the start
    assert np.all(difference[150:] < 1e-3 * np.max(np.abs(ours)))
    assert difference[250] < difference[50] * 0.94**150


def test_rasta_filter_streaming_in_chunks_equals_batch():
    log_bands = random_log_bands(frames=97)
    batch, _ = rasta_filter(log_bands, PLP)
    state, pieces = None, []
    for start, stop in [(0, 1), (1, 5), (5, 5), (5, 60), (60, 97)]:
        piece, state = rasta_filter(log_bands[start:stop], PLP, state)
        pieces.append(piece)
    np.testing.assert_allclose(np.concatenate(pieces), batch, atol=1e-12)


def test_equal_loudness_is_hermansky_omega_form_up_to_its_limit():
    frequencies_hz = np.linspace(10, 8000, 200)
    omega_squared = (2 * np.pi * frequencies_hz) ** 2
    hermansky = (omega_squared + 56.8e6) * omega_squared**2 / ((omega_squared + 6.3e6) ** 2 * (omega_squared + 0.38e9))
    ratio = equal_loudness(frequencies_hz) / hermansky
    np.testing.assert_allclose(ratio, 1.0, rtol=5e-3)  # same curve; rastamat rounds the constants
    assert equal_loudness(0.0) == 0.0


def test_band_autocorrelation_is_the_inverse_fft_of_the_symmetric_spectrum():
    bands = np.random.default_rng(5).uniform(0.1, 2.0, (4, 21))
    symmetric = np.concatenate([bands, bands[:, -2:0:-1]], axis=1)  # length 2(M − 1)
    expected = np.real(np.fft.ifft(symmetric, axis=1))[:, :13]
    np.testing.assert_allclose(bands_to_autocorrelation(bands, 12), expected, atol=1e-12)


def rasta_plp_of(samples):
    config = preset_config("default")
    window = hamming_window(config.windowLengthSamples)
    frames = frame_signal(samples, config.windowLengthSamples, config.hopLengthSamples) * window
    power = power_spectrum(frames, config.fftSize, window)
    cepstra, _ = rasta_plp_cepstra(power, config.rastaPlp, fft_size=config.fftSize, sample_rate_hz=16000.0)
    return cepstra


def test_rasta_plp_cepstra_forget_a_fixed_channel_gain_and_colouring():
    # RASTA's purpose: a fixed microphone colouring is a constant in the log bands, which the band-pass removes.
    speech = golden_signal("speech", 16000.0).astype(np.float64)
    coloured = 0.3 * lfilter([1.0, 0.5], [1.0], speech)  # −10 dB and a gentle spectral tilt
    clean_cepstra, coloured_cepstra = rasta_plp_of(speech), rasta_plp_of(coloured)
    speech_frames = slice(120, 180)  # 1.2–1.8 s: speech, > 50 frames after the start
    gap = np.abs(clean_cepstra[speech_frames] - coloured_cepstra[speech_frames]).mean()
    spread = np.abs(clean_cepstra[speech_frames] - clean_cepstra[speech_frames].mean(axis=0)).mean()
    assert gap < 0.25 * spread


def test_plp_all_pole_model_fits_the_compressed_auditory_spectrum_it_was_fitted_to():
    # Steps 7–8 together: the order-12 model spectrum g/|A(e^{iω})|² at the band points ω_m = π·m/(M−1)
    # follows the auditory spectrum C (a wrong cosine transform or band spacing would not).
    from speechface_training.features.lpc import levinson_durbin
    from speechface_training.features.rasta_plp import auditory_spectrum

    config = preset_config("default")
    speech = golden_signal("speech", 16000.0).astype(np.float64)
    window = hamming_window(400)
    power = power_spectrum(frame_signal(speech, 400, 160) * window, 512, window)
    compressed, _ = auditory_spectrum(power, config.rastaPlp, fft_size=512, sample_rate_hz=16000.0, state=None)
    r = bands_to_autocorrelation(compressed, 12)
    a, gain = levinson_durbin(r, 12)
    omegas = np.pi * np.arange(21) / 20  # (M,)
    response = np.exp(-1j * omegas[:, None] * np.arange(13)[None, :]) @ a.T  # (M, frames): A(e^{iω})
    model = gain[None, :] / np.abs(response) ** 2  # (M, frames)
    log_error = np.abs(np.log(model / compressed.T))[1:-1]  # inner bands (edges are copies)
    assert np.median(log_error) < 0.04  # natural log, ±4 %: measured 0.028; bands spaced π/M instead give 0.059
