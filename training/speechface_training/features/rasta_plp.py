"""RASTA-PLP cepstra (Hermansky 1990 "Perceptual linear predictive analysis of speech"; Hermansky & Morgan 1994
"RASTA processing of speech"; stage by stage as in D. Ellis's rastamat `rastaplp.m`). float64.

Per frame t, from the power spectrum P[t, k] of the Hamming-windowed frame (no pre-emphasis: the equal-loudness
curve does that job):
  1. critical bands:  B[t, b] = Σ_k ψ(bark(f_k) − z_b)·P[t, k]             (frames, bands)
  2. log:             L[t, b] = ln(max(B[t, b], logFloor))
  3. RASTA:           R[t, b] = Σ_{j=0}^{4} n_j·L[t−j, b] + pole·R[t−1, b]   causal IIR over time, per band
  4. equal loudness:  S[t, b] = exp(R[t, b])·E(f_b)
  5. compression:     C[t, b] = S[t, b]^compressionExponent
  6. edge bands:      C[t, 0] = C[t, 1], C[t, M−1] = C[t, M−2]  (E(0 Hz) = 0 and the top band is half-empty)
  7. autocorrelation: r[t, k] = inverse DFT of C as a symmetric power spectrum sampled at M points on [0, π]
  8. all-pole model:  Levinson–Durbin of order p on r, then cepstra c1..cN, then the lifter c_n·n^lifterExponent

RASTA initial state (our rule, chosen for streaming): before the first frame the log bands are taken to have
been constant at the first frame's values forever, and the output 0. The numerator sums to 0, so that is the
filter's steady state: the first output is 0 and the filter settles on its own. (rastamat instead zeroes the first
four outputs and starts the IIR from the FIR state; after those frames the two differ by a term that decays as
pole^t, tested against spafe's copy of it.) The filter's group delay is about 2 frames: latency, not look-ahead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from speechface_training.features.config import RastaPlpConfig
from speechface_training.features.lpc import levinson_durbin, lpc_to_cepstrum
from speechface_training.features.spectrum import bin_frequencies_hz


def hz_to_bark(frequency_hz: np.ndarray | float) -> np.ndarray:
    """Bark scale of Hermansky/rastamat: z = 6·asinh(f/600), f in Hz → Bark."""
    return 6.0 * np.arcsinh(np.asarray(frequency_hz, dtype=np.float64) / 600.0)


def bark_to_hz(bark: np.ndarray | float) -> np.ndarray:
    """Inverse of `hz_to_bark`: f = 600·sinh(z/6), Bark → Hz."""
    return 600.0 * np.sinh(np.asarray(bark, dtype=np.float64) / 6.0)


def critical_band_curve(bark_offset: np.ndarray) -> np.ndarray:
    """Hermansky's critical-band masking curve ψ(Δ), Δ = bark(f) − band centre in Bark:
    0 for Δ < −1.3; 10^(2.5·(Δ + 0.5)) for −1.3 ≤ Δ ≤ −0.5; 1 for |Δ| < 0.5; 10^(−(Δ − 0.5)) for 0.5 ≤ Δ ≤ 2.5;
    0 for Δ > 2.5."""
    delta = np.asarray(bark_offset, dtype=np.float64)
    weights = np.where(delta < -0.5, 10.0 ** (2.5 * (delta + 0.5)), 1.0)
    weights = np.where(delta >= 0.5, 10.0 ** (-(delta - 0.5)), weights)
    return np.where((delta < -1.3) | (delta > 2.5), 0.0, weights)


def band_centres_bark(config: RastaPlpConfig) -> np.ndarray:
    """Band centres (bands,), Bark: equally spaced from bark(lowHz) to bark(highHz), both included."""
    return np.linspace(hz_to_bark(config.lowHz), hz_to_bark(config.highHz), config.bandCount)


def bark_filterbank(config: RastaPlpConfig, *, fft_size: int, sample_rate_hz: float) -> np.ndarray:
    """Critical-band weights (bands, fft_size//2 + 1): W[b, k] = ψ(bark(k·fs/fft_size) − z_b)."""
    bin_bark = hz_to_bark(bin_frequencies_hz(fft_size, sample_rate_hz))  # (bins,)
    return critical_band_curve(bin_bark[None, :] - band_centres_bark(config)[:, None])


def equal_loudness(frequency_hz: np.ndarray) -> np.ndarray:
    """Hermansky 1990's equal-loudness curve in rastamat's normalisation (→ 1 as f → ∞), f in Hz:
    E(f) = (f²/(f² + 1.6e5))²·(f² + 1.44e6)/(f² + 9.61e6). This is (ω² + 56.8e6)·ω⁴ / ((ω² + 6.3e6)²·(ω² + 0.38e9))
    with ω = 2πf, divided by its limit; the paper's extra term for f > 5 kHz is not used."""
    f_squared = np.asarray(frequency_hz, dtype=np.float64) ** 2
    return (f_squared / (f_squared + 1.6e5)) ** 2 * (f_squared + 1.44e6) / (f_squared + 9.61e6)


@dataclass(frozen=True)
class RastaState:
    """State of the RASTA filter between calls: the last 4 log-band inputs and the last output."""

    past_inputs: np.ndarray  # (4, bands): L[t−1], L[t−2], L[t−3], L[t−4], newest first, natural log units
    past_output: np.ndarray  # (bands,): R[t−1]


def initial_rasta_state(first_log_bands: np.ndarray) -> RastaState:
    """The steady state for a constant past equal to the first frame (bands,): output 0 (see module doc)."""
    first = np.asarray(first_log_bands, dtype=np.float64)
    return RastaState(past_inputs=np.tile(first, (4, 1)), past_output=np.zeros_like(first))


def rasta_filter(
    log_bands: np.ndarray, config: RastaPlpConfig, state: RastaState | None = None
) -> tuple[np.ndarray, RastaState | None]:
    """RASTA band-pass over time, per band: (frames, bands) → (frames, bands), plus the state after the last frame.

        R[t] = n0·L[t] + n1·L[t−1] + n2·L[t−2] + n3·L[t−3] + n4·L[t−4] + pole·R[t−1]

    `state=None` starts from `initial_rasta_state(log_bands[0])`. Calling it on consecutive chunks with the state
    returned gives exactly the result of one call on the whole (streaming == batch). Zero frames: state unchanged.
    """
    log_bands = np.asarray(log_bands, dtype=np.float64)
    if log_bands.shape[0] == 0:
        return log_bands.copy(), state
    if state is None:
        state = initial_rasta_state(log_bands[0])
    numerator = np.asarray(config.rastaNumerator, dtype=np.float64)  # (5,)
    history = np.concatenate([state.past_inputs[::-1], log_bands], axis=0)  # (4 + frames, bands), oldest first
    output = np.empty_like(log_bands)
    previous = state.past_output.copy()
    for t in range(log_bands.shape[0]):
        # history[t + 4 − j] is L[t − j]
        fir = sum(numerator[j] * history[t + 4 - j] for j in range(5))
        previous = fir + config.rastaPole * previous
        output[t] = previous
    new_state = RastaState(past_inputs=history[-1:-5:-1].copy(), past_output=previous.copy())
    return output, new_state


def bands_to_autocorrelation(compressed_bands: np.ndarray, max_lag: int) -> np.ndarray:
    """Autocorrelation of the auditory spectrum: (frames, M) → (frames, max_lag + 1).

    C[t, 0..M−1] are power-spectrum samples at M equally spaced points on [0, π]; the inverse DFT of their
    symmetric extension (length 2(M−1)) is
        r[t, k] = (C[t, 0] + (−1)^k·C[t, M−1] + 2·Σ_{m=1}^{M−2} C[t, m]·cos(π·k·m/(M−1))) / (2(M−1))
    """
    compressed_bands = np.asarray(compressed_bands, dtype=np.float64)
    band_total = compressed_bands.shape[-1]
    m = np.arange(band_total, dtype=np.float64)
    k = np.arange(max_lag + 1, dtype=np.float64)
    weights = 2.0 * np.cos(np.pi * k[:, None] * m[None, :] / (band_total - 1))  # (lags, M)
    weights[:, 0] = 1.0
    weights[:, -1] = np.cos(np.pi * k)  # (−1)^k
    return compressed_bands @ weights.T / (2.0 * (band_total - 1))


def auditory_spectrum(
    power: np.ndarray, config: RastaPlpConfig, *, fft_size: int, sample_rate_hz: float, state: RastaState | None
) -> tuple[np.ndarray, RastaState | None]:
    """Steps 1–6: power spectrum (frames, bins) → compressed auditory spectrum C (frames, bands), RASTA state."""
    filterbank = bark_filterbank(config, fft_size=fft_size, sample_rate_hz=sample_rate_hz)  # (bands, bins)
    band_power = power @ filterbank.T  # (frames, bands)
    log_bands = np.log(np.maximum(band_power, config.logFloor))
    filtered, state = rasta_filter(log_bands, config, state)
    loudness = equal_loudness(bark_to_hz(band_centres_bark(config)))  # (bands,)
    compressed = (np.exp(filtered) * loudness[None, :]) ** config.compressionExponent
    compressed[:, 0] = compressed[:, 1]
    compressed[:, -1] = compressed[:, -2]
    return compressed, state


def rasta_plp_cepstra(
    power: np.ndarray,
    config: RastaPlpConfig,
    *,
    fft_size: int,
    sample_rate_hz: float,
    state: RastaState | None = None,
) -> tuple[np.ndarray, RastaState | None]:
    """RASTA-PLP cepstra c1..cN: power spectrum (frames, fft_size//2 + 1) → (frames, cepstrumCount), RASTA state.

    `power` is `spectrum.power_spectrum` of the Hamming-windowed frames (not pre-emphasised).
    """
    compressed, state = auditory_spectrum(power, config, fft_size=fft_size, sample_rate_hz=sample_rate_hz, state=state)
    r = bands_to_autocorrelation(compressed, config.order)
    a, _ = levinson_durbin(r, config.order, floor=config.autocorrelationFloor)
    cepstra = lpc_to_cepstrum(a, config.cepstrumCount)
    if config.lifterExponent != 0.0:
        cepstra = cepstra * np.arange(1, config.cepstrumCount + 1, dtype=np.float64) ** config.lifterExponent
    return cepstra, state
