"""`prepare`, `align --grid` and `features --prepared` as Ray tasks give what their serial runs give, and a Ray
`prepare` interrupted mid-run resumes like a serial one.

One local Ray instance for the module (`ray.init(num_cpus=2, include_dashboard=False)`, shut down after); the
engine uses an instance that is already running. Data: two copies of the committed GRID s1 clip
`tests/fixtures/grid-s1-bbaf2n.mp4` (CC BY 4.0), "bin blue at f two now".
"""

import contextlib
import io
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

ray = pytest.importorskip("ray")

from speechface_training import prepare as prepare_module  # noqa: E402
from speechface_training.cli import main  # noqa: E402
from speechface_training.dataset import Augmentation, FeatureCache, clip_features  # noqa: E402
from speechface_training.engine import EngineSettings  # noqa: E402
from speechface_training.feature_fill import fill_feature_cache  # noqa: E402
from speechface_training.features import extract_features_at_rate  # noqa: E402
from speechface_training.features.config import preset_config  # noqa: E402
from speechface_training.golden import SPEECH_WAV  # noqa: E402
from speechface_training.prepare import prepare_folder  # noqa: E402
from speechface_training.video import load_prepared_clip, read_manifest  # noqa: E402

CLIP = Path(__file__).parent / "fixtures" / "grid-s1-bbaf2n.mp4"
NAMES = ("a", "b")
GRID_ALIGN = "0 10000 sil\n10000 20000 bin\n20000 30000 blue\n30000 40000 at\n40000 50000 f\n50000 60000 two\n"
GRID_ALIGN += "60000 70000 now\n70000 74500 sil\n"  # GRID's word timings; the aligner reads only the words
RAY = EngineSettings(kind="ray")


@pytest.fixture(scope="module", autouse=True)
def ray_instance():
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)  # never a running cluster
    yield
    ray.shutdown()


@pytest.fixture(scope="module")
def videos(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("videos")
    for name in NAMES:
        shutil.copy(CLIP, folder / f"{name}.mp4")
    (folder / "split.tsv").write_text("clip\tsplit\na\ttrain\nb\tval\n", encoding="utf-8")
    return folder


@pytest.fixture(scope="module")
def serial_prepared(videos, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("serial") / "prepared"
    prepare_folder(videos, out, progress=False)
    return out


@pytest.fixture(scope="module")
def interrupted_then_resumed(videos, tmp_path_factory):
    """A Ray prepare interrupted while the driver writes its second clip, then the command line resumed with
    --engine ray: (output folder, clip names whole after the interruption, partial files left, exit status)."""
    out = tmp_path_factory.mktemp("ray") / "prepared"
    real_store, stored = prepare_module._store_record, []

    def interrupted_at_the_second(out_dir, name, record, files=None):
        if stored:
            raise KeyboardInterrupt
        real_store(out_dir, name, record, files)
        stored.append(name)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(prepare_module, "_store_record", interrupted_at_the_second)
        with pytest.raises(KeyboardInterrupt):
            prepare_folder(videos, out, progress=False, engine=RAY)
    whole = sorted(path.stem for path in (out / "clips").glob("*.json"))
    partials = sorted(path.name for path in out.rglob("*.partial"))
    with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()) as printed:
        status = main(["prepare", "--videos", str(videos), "--out", str(out), "--no-progress", "--engine", "ray"])
    return out, whole, partials, status, printed.getvalue()


def _arrays(path: Path) -> dict[str, np.ndarray]:
    with np.load(path, allow_pickle=False) as data:
        return {key: data[key] for key in data.files}


def test_an_interrupted_ray_prepare_leaves_whole_clips_only(interrupted_then_resumed):
    _, whole, partials, _, _ = interrupted_then_resumed
    assert len(whole) == 1 and whole[0] in NAMES
    assert partials == []


def test_the_resumed_ray_prepare_prepares_only_the_clip_that_was_missing(interrupted_then_resumed):
    _, _, _, status, printed = interrupted_then_resumed
    assert status == 0
    assert "prepared 2 clips (1 now, 1 from the cache)" in printed


def test_a_resumed_ray_prepare_holds_exactly_what_a_serial_prepare_writes(interrupted_then_resumed, serial_prepared):
    out = interrupted_then_resumed[0]
    manifest, serial = read_manifest(out), read_manifest(serial_prepared)
    for key in ("clips", "failures", "counts", "settingsHash"):
        assert manifest[key] == serial[key], key
    for name in NAMES:
        arrays, expected = _arrays(out / "clips" / f"{name}.npz"), _arrays(serial_prepared / "clips" / f"{name}.npz")
        assert arrays.keys() == expected.keys()
        for key, values in expected.items():
            np.testing.assert_array_equal(arrays[key], values, err_msg=f"{name} {key}")
        samples, rate = load_prepared_clip(out / "clips" / f"{name}.npz").load_audio()
        expected_samples, expected_rate = load_prepared_clip(serial_prepared / "clips" / f"{name}.npz").load_audio()
        assert rate == expected_rate
        np.testing.assert_array_equal(samples, expected_samples)
        record = json.loads((out / "clips" / f"{name}.json").read_text())
        assert record == json.loads((serial_prepared / "clips" / f"{name}.json").read_text())


def test_ray_alignments_are_the_serial_alignments(tmp_path):
    grid = tmp_path / "grid"
    (grid / "clips").mkdir(parents=True)
    (grid / "align").mkdir()
    shutil.copy(CLIP, grid / "clips" / "bbaf2n.mp4")
    (grid / "align" / "bbaf2n.align").write_text(GRID_ALIGN, encoding="utf-8")
    with contextlib.redirect_stdout(io.StringIO()) as printed:
        assert main(["align", "--grid", str(grid), "--out", str(tmp_path / "serial")]) == 0
        assert main(["align", "--grid", str(grid), "--out", str(tmp_path / "ray"), "--engine", "ray"]) == 0
    assert printed.getvalue().count("align: grid-s1: 1 aligned") == 2
    serial = (tmp_path / "serial" / "grid-s1" / "bbaf2n.tsv").read_text(encoding="utf-8")
    assert (tmp_path / "ray" / "grid-s1" / "bbaf2n.tsv").read_text(encoding="utf-8") == serial
    assert "\tB\tbin\n" in serial, "the serial alignment itself is real: /b/ of 'bin' is placed"


def test_a_ray_feature_fill_writes_the_entries_train_computes(serial_prepared, tmp_path):
    options = {"augmented_copies": 1, "progress": False}
    serial = fill_feature_cache(serial_prepared, cache_dir=tmp_path / "serial", **options)
    filled = fill_feature_cache(serial_prepared, cache_dir=tmp_path / "ray", engine=RAY, **options)
    assert (serial.computed, filled.computed) == (3, 3), "a: clean + 1 perturbed copy (train), b: clean (val)"
    config = preset_config("default")
    ray_cache = FeatureCache(tmp_path / "ray", config.to_dict())
    serial_cache = FeatureCache(tmp_path / "serial", config.to_dict())
    entries = sorted(path.stem for path in serial_cache.directory.glob("*.npy"))
    assert entries == sorted(path.stem for path in ray_cache.directory.glob("*.npy"))
    for entry in entries:
        name, augmentation = entry.split("-", 1)
        np.testing.assert_array_equal(ray_cache.load(name, augmentation), serial_cache.load(name, augmentation))
    samples, rate = load_prepared_clip(serial_prepared / "clips" / "b.npz").load_audio()
    expected = clip_features(
        samples,
        rate,
        Augmentation(),
        feature_rate_hz=float(config.to_dict()["sampleRateHz"]),
        extract=lambda resampled: extract_features_at_rate(resampled, config),
    )
    np.testing.assert_array_equal(ray_cache.load("b", "clean"), np.asarray(expected, dtype=np.float32))


def test_features_of_audio_files_under_ray_print_and_write_what_the_serial_run_does(tmp_path, capsys):
    broken = tmp_path / "broken.wav"
    broken.write_bytes(b"not audio")
    files = [str(SPEECH_WAV), str(broken)]
    assert main(["features", *files, "--out", str(tmp_path / "serial")]) == 1
    serial = capsys.readouterr().out
    assert main(["features", *files, "--out", str(tmp_path / "ray"), "--engine", "ray"]) == 1
    assert capsys.readouterr().out == serial
    written = SPEECH_WAV.stem + ".features.json"
    assert (tmp_path / "ray" / written).read_text() == (tmp_path / "serial" / written).read_text()
