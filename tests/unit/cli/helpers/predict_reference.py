"""The Python reference runtime's FAP track for a WAV: python predict_reference.py SIDECAR IN.wav → JSON on stdout
{"times": (N,), "faps": (K,), "values": (N, K)}. Channels are averaged, as the TypeScript WAV reader does."""

import json
import sys
from pathlib import Path

import soundfile as sf

sys.path.insert(0, str(Path(__file__).resolve().parents[4] / "training"))
from speechface_training.runtime import predict_faps

samples, rate = sf.read(sys.argv[2], dtype="float64", always_2d=True)  # (N, channels)
track = predict_faps(sys.argv[1], samples.mean(axis=1), float(rate))
json.dump(
    {
        "times": track.times_s.tolist(),
        "faps": track.fap_ids.tolist(),
        "values": track.values.tolist(),
    },
    sys.stdout,
)
