"""Typed errors of the feature extractor: each carries a stable `code` and says what went wrong and how to fix it."""

from __future__ import annotations

# Codes shared with the TypeScript runtime (`SPEECHFACE_ERROR_FIXES` in src/errors.ts): the same problem has the
# same code on both sides. A TypeScript unit test reads this tuple and checks each code is in that table.
SHARED_FEATURE_ERROR_CODES = (
    "INVALID_FEATURE_CONFIG",
    "INVALID_SAMPLE_TYPE",
    "NON_FINITE_SAMPLES",
    "SAMPLES_OUT_OF_RANGE",
    "INVALID_NORMALIZATION",
    "NON_FINITE_FEATURES",
    "UNSUPPORTED_SAMPLE_RATE",
)
# Codes of the training tools only (presets and golden files have no TypeScript counterpart).
TRAINING_ONLY_ERROR_CODES = (
    "UNKNOWN_FEATURE_PRESET",
    "INVALID_GOLDEN",
    "MISSING_FIXTURE",
    "UNKNOWN_GOLDEN_SIGNAL",
)
FEATURE_ERROR_CODES = SHARED_FEATURE_ERROR_CODES + TRAINING_ONLY_ERROR_CODES


class FeatureError(ValueError):
    """Bad input or configuration for the audio features.

    `code` is one of `FEATURE_ERROR_CODES` (SCREAMING_SNAKE, as in the TypeScript runtime); the message names the
    problem and the fix.
    """

    def __init__(self, code: str, message: str) -> None:
        if code not in FEATURE_ERROR_CODES:
            raise ValueError(f"unknown feature error code {code!r}: add it to FEATURE_ERROR_CODES")
        super().__init__(f"{code}: {message}")
        self.code = code
