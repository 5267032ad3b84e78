"""Typed errors of the feature extractor: each carries a stable `code` and says what went wrong and how to fix it."""

from __future__ import annotations


class FeatureError(ValueError):
    """Bad input or configuration for the audio features.

    `code` is a stable machine-readable name (the TypeScript port uses the same codes); the message names the
    problem and the fix.
    """

    def __init__(self, code: str, message: str) -> None:
        super().__init__(f"{code}: {message}")
        self.code = code
