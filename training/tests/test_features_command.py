import json

import numpy as np
import soundfile

from speechface_training.cli import main
from speechface_training.golden import SPEECH_WAV, decode_array


def test_features_command_summarises_a_wav_and_writes_its_features(tmp_path, capsys):
    assert main(["features", str(SPEECH_WAV), "--preset", "paper", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "266 frames × 18 (paper)" in out and "lpcc1" in out and "energy" in out
    record = json.loads((tmp_path / "grid-s1-bbaf3s.features.json").read_text())
    assert record["featureNames"][-2:] == ["f0", "energy"]
    assert decode_array(record["raw"]).shape == (266, 18)


def test_features_command_reports_a_bad_file_and_goes_on(tmp_path, capsys):
    bad = tmp_path / "broken.wav"
    bad.write_bytes(b"not audio")
    stereo = tmp_path / "stereo.wav"
    soundfile.write(str(stereo), np.zeros((16000, 2)), 16000)
    assert main(["features", str(bad), str(stereo)]) == 1
    out = capsys.readouterr().out
    assert "broken.wav" in out and "stereo.wav: 1.00 s at 16000 Hz → 98 frames × 39 (default)" in out
