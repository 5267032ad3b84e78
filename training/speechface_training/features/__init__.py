"""Audio features: the Python reference that `src/features/` mirrors line by line.

Use:

    from speechface_training.features import preset_config, extract_features, causal_normalize, feature_statistics

    config = preset_config("default")                     # or "paper"; FeatureConfig.from_dict(sidecar["features"])
    raw = extract_features(samples, 44100.0, config)      # (N,) float in [-1, 1] → (frames, featureDimension)
    mean, std = feature_statistics(raw_per_clip)          # training-set statistics → sidecar "normalization"
    normalized, _ = causal_normalize(raw, config, prior_mean=mean, prior_std=std)   # config.normalization.kind
    normalized = global_normalize(raw, config, mean=mean, std=std)                  # == "causal" / "global"

    config.to_dict()               # the sidecar's "features" object
    feature_names(config)          # the sidecar's "featureNames"; feature_dimension(config) its length
    feature_lookahead_seconds(config)   # 0.0: no feature reads audio past its frame's end
    frame_count(n_samples, config.windowLengthSamples, config.hopLengthSamples)

Frame i covers samples [i·hop, i·hop + window) at `config.sampleRateHz`; its centre is (i·hop + window/2)/fs s.
All maths is float64; bad input raises `FeatureError` (a ValueError with a `code`). See each module's doc
for the formulae: framing, spectrum, lpc, mel, rasta_plp, pitch, energy, normalization, resample, extractor.
"""

from speechface_training.features.config import (
    PRESET_NAMES,
    EnergyConfig,
    FeatureConfig,
    LpcConfig,
    MelConfig,
    NormalizationConfig,
    PitchConfig,
    PresetTiming,
    RastaPlpConfig,
    default_config,
    feature_dimension,
    feature_lookahead_seconds,
    feature_names,
    paper_config,
    preset_config,
    preset_timing,
)
from speechface_training.features.errors import FeatureError
from speechface_training.features.extractor import extract_features, extract_features_at_rate
from speechface_training.features.framing import frame_count
from speechface_training.features.normalization import (
    CausalNormalizerState,
    causal_normalize,
    feature_statistics,
    global_normalize,
)
from speechface_training.features.resample import resample_to_rate

__all__ = [
    "PRESET_NAMES",
    "CausalNormalizerState",
    "EnergyConfig",
    "FeatureConfig",
    "FeatureError",
    "LpcConfig",
    "MelConfig",
    "NormalizationConfig",
    "PitchConfig",
    "PresetTiming",
    "RastaPlpConfig",
    "causal_normalize",
    "default_config",
    "extract_features",
    "extract_features_at_rate",
    "feature_dimension",
    "feature_lookahead_seconds",
    "feature_names",
    "feature_statistics",
    "frame_count",
    "global_normalize",
    "paper_config",
    "preset_config",
    "preset_timing",
    "resample_to_rate",
]
