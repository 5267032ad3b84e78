import librosa
import numpy as np
import pytest
from scipy.linalg import solve_toeplitz
from scipy.signal import lfilter

from speechface_training.features.framing import hamming_window
from speechface_training.features.lpc import autocorrelation, levinson_durbin, lpc_cepstra, lpc_to_cepstrum

# A stable AR(4) process: poles at 0.9·e^{±0.3πi} and 0.8·e^{±0.7πi}
AR4 = np.real(
    np.poly(
        [
            0.9 * np.exp(0.3j * np.pi),
            0.9 * np.exp(-0.3j * np.pi),
            0.8 * np.exp(0.7j * np.pi),
            0.8 * np.exp(-0.7j * np.pi),
        ]
    )
)


def ar_process(coefficients, samples, seed=0):
    excitation = np.random.default_rng(seed).standard_normal(samples)
    return lfilter([1.0], coefficients, excitation)


def test_levinson_matches_scipy_toeplitz_solve_on_speech_like_frames():
    rng = np.random.default_rng(1)
    frames = np.stack([ar_process(AR4, 156, seed=s) for s in range(5)]) * hamming_window(156)
    frames += 1e-3 * rng.standard_normal(frames.shape)
    r = autocorrelation(frames, 10)
    a, error = levinson_durbin(r, 10)
    for t in range(frames.shape[0]):
        expected = solve_toeplitz(r[t, :10], -r[t, 1:11])
        np.testing.assert_allclose(a[t, 1:], expected, rtol=1e-9, atol=1e-11)
        np.testing.assert_allclose(error[t], r[t, 0] + np.dot(a[t, 1:], r[t, 1:11]), rtol=1e-9)


def test_autocorrelation_matches_numpy_correlate():
    frame = np.random.default_rng(2).standard_normal((1, 50))
    full = np.correlate(frame[0], frame[0], mode="full")[49:]
    np.testing.assert_allclose(autocorrelation(frame, 12)[0], full[:13], rtol=1e-12)


def test_levinson_recovers_a_known_ar4_process():
    signal = ar_process(AR4, 200_000)
    a, _ = levinson_durbin(autocorrelation(signal[None, :], 4), 4)
    np.testing.assert_allclose(a[0], AR4, atol=0.01)


def test_autocorrelation_lpc_agrees_with_librosa_burg_on_a_long_ar_process():
    # librosa.lpc uses Burg's method, not autocorrelation: they agree only where both converge to the truth
    signal = ar_process(AR4, 50_000, seed=3)
    ours, _ = levinson_durbin(autocorrelation(signal[None, :], 4), 4)
    np.testing.assert_allclose(ours[0], librosa.lpc(signal, order=4), atol=0.01)


def test_lpc_cepstrum_matches_the_fft_cepstrum_of_the_all_pole_model():
    fft_size = 8192
    spectrum = np.fft.rfft(AR4, n=fft_size)
    real_cepstrum = np.fft.irfft(-np.log(np.abs(spectrum)), n=fft_size)  # cepstrum of log|1/A|
    ours = lpc_to_cepstrum(AR4[None, :], 20)[0]
    np.testing.assert_allclose(ours, 2.0 * real_cepstrum[1:21], atol=1e-9)


def test_silent_frame_gives_flat_model_and_zero_cepstra():
    cepstra = lpc_cepstra(np.zeros((3, 156)), order=10, count=8, floor=1e-9)
    assert np.all(cepstra == 0.0)


@pytest.mark.parametrize("order", [1, 10, 20])
def test_levinson_gives_a_stable_filter(order):
    frames = np.random.default_rng(4).uniform(-1, 1, (20, 156)) * hamming_window(156)
    a, error = levinson_durbin(autocorrelation(frames, order), order)
    assert np.all(error > 0)
    for t in range(20):
        assert np.max(np.abs(np.roots(a[t]))) < 1.0
