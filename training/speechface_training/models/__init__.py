"""Speech-to-FAP networks: `paper` (the 2003 BP network) and `default` (ours)."""

from speechface_training.models.default import DefaultNet, DefaultNetConfig
from speechface_training.models.paper import PaperNet, PaperNetConfig, bits_for_patterns, pattern_codes

__all__ = ["DefaultNet", "DefaultNetConfig", "PaperNet", "PaperNetConfig", "bits_for_patterns", "pattern_codes"]
