import json
from dataclasses import asdict

import numpy as np
import pytest
import torch

from speechface_training.models.phonetic import BILABIAL_CLASS_NAME, CLASS_NAMES, PhoneticNet, PhoneticNetConfig
from speechface_training.phones.timing import PhoneSegment
from speechface_training.phonetic_train import (
    UNKNOWN,
    PhoneticTrainConfig,
    Utterance,
    batch_loss,
    class_templates,
    classes_at,
    settled_silence,
    to_batchable,
)
from speechface_training.runtime import assemble_windows


def _net(architecture: str, **kwargs) -> PhoneticNet:
    torch.manual_seed(0)
    config = PhoneticNetConfig(architecture=architecture, feature_dimension=5, output_dimension=3, **kwargs)
    net = PhoneticNet(config).eval()
    net.set_output_statistics(torch.tensor([1.0, -2.0, 3.0]), torch.tensor([10.0, 20.0, 30.0]))
    return net


def _minimise_batch_loss(net: PhoneticNet, item, arguments: dict, steps: int = 100) -> None:
    """`steps` Adam steps (lr 1e-2) on batch_loss of the one item."""
    optimiser = torch.optim.Adam(net.parameters(), lr=1e-2)
    for _ in range(steps):
        loss = batch_loss(net, [item], **arguments)
        optimiser.zero_grad()
        loss.total.backward()
        optimiser.step()


def _utterance(frames: np.ndarray, centres: np.ndarray, **fields) -> Utterance:
    n = len(centres)
    defaults = dict(
        targets=np.zeros((n, 3), np.float32),
        fap_valid=np.ones(n, bool),
        phones=np.full((n, 1), UNKNOWN),
        rest=np.zeros(n, bool),
    )
    return Utterance("u", "voice", frames, centres, clean=True, **{**defaults, **fields})


@pytest.mark.parametrize("architecture", ["trunk", "posterior"])
def test_sequence_mode_training_sees_exactly_the_runtime_windows(architecture):
    net = _net(architecture, phone_offsets_frames=(-8, 0, 4))
    frames = np.random.default_rng(0).normal(size=(40, 5)).astype(np.float32)  # (F, D)
    centres = np.array([-1, 3, 7, 19, 35, 39, 43])  # one phase mod 4 (25 fps); beyond both ends (clamped)
    item = to_batchable(_utterance(frames, centres), lambda x: x, past=25, future=4, stride=2)
    with torch.no_grad():
        hidden = net.trunk(torch.from_numpy(item.frames).T[None])[0]  # (C, P)
        from_sequence, _ = net.heads(hidden[:, torch.from_numpy(item.starts // 2)].T)
        windows = assemble_windows(frames, centres, past_frames=25, future_frames=4)
        from_windows = net(torch.from_numpy(windows))
    torch.testing.assert_close(from_sequence * net.output_std + net.output_mean, from_windows, atol=1e-4, rtol=1e-5)


def test_a_phone_offset_outside_the_window_is_refused():
    with pytest.raises(ValueError, match="inside the window"):
        _net("posterior", phone_offsets_frames=(0, 5))


def test_frames_get_the_class_of_the_phone_they_fall_in_and_unknown_in_gaps():
    segments = [PhoneSegment(0.0, 0.2, "SIL"), PhoneSegment(0.2, 0.3, "B"), PhoneSegment(0.4, 0.5, "AA")]
    labels = classes_at(segments, np.array([0.1, 0.25, 0.35, 0.45, 0.9]))
    assert [CLASS_NAMES[c] if c != UNKNOWN else None for c in labels] == [
        "silence",
        BILABIAL_CLASS_NAME,
        None,
        "open",
        None,
    ]


def test_rest_starts_150_ms_after_speech_ends_and_stops_100_ms_before_it_starts():
    times = np.array([0.05, 0.15, 1.05, 1.20, 2.5, 2.95])
    rest = settled_silence([(0.0, 0.2), (1.0, 3.0)], (0.2, 1.0), times)
    assert rest.tolist() == [True, False, False, True, True, True]


def test_rest_and_closure_pull_a_voice_without_video_to_the_closed_neutral():
    net = _net("trunk")
    frames = np.random.default_rng(1).normal(size=(40, 5)).astype(np.float32)
    centres = np.array([3, 7, 11, 15])
    bilabial = CLASS_NAMES.index(BILABIAL_CLASS_NAME)
    utterance = _utterance(
        frames,
        centres,
        targets=np.full((4, 3), np.nan, np.float32),
        fap_valid=np.zeros(4, bool),
        phones=np.array([[UNKNOWN], [bilabial], [UNKNOWN], [UNKNOWN]]),
        rest=np.array([True, False, False, True]),
    )
    item = to_batchable(utterance, lambda x: x, past=25, future=4, stride=2)
    mean, std = np.array([100.0, 300.0, 200.0]), np.array([10.0, 20.0, 30.0])  # the neutral is far from the mean
    config = PhoneticTrainConfig(constraint_weight=1.0, phone_weight=0.0)
    arguments = dict(mean=mean, std=std, lip_columns=np.array([0, 1, 2]), opening_columns=(0, 1), config=config)
    first = batch_loss(net, [item], **arguments).constraint
    _minimise_batch_loss(net, item, arguments)
    assert first > 0.5
    assert batch_loss(net, [item], **arguments).constraint < 0.05 * first


def test_class_templates_are_the_mean_standardised_s1_face_of_each_class():
    open_class, spread = CLASS_NAMES.index("open"), CLASS_NAMES.index("spread")
    s1 = _utterance(np.zeros((10, 5), np.float32), np.arange(4),
                    targets=np.array([[10, 0, 0], [30, 0, 0], [99, 0, 0], [5, 0, 0]], np.float32),
                    fap_valid=np.array([True, True, False, True]),
                    phones=np.array([[open_class], [open_class], [open_class], [spread]]))  # fmt: skip
    s1.voice = "grid-s1"
    templates = class_templates([s1], mean=np.zeros(3), std=np.array([10.0, 1.0, 1.0]), offset_column=0)
    assert templates[open_class].tolist() == [2.0, 0.0, 0.0]  # (10 + 30) / 2 / 10: the frame without a face ignored
    assert templates[spread].tolist() == [0.5, 0.0, 0.0]
    assert np.isnan(templates[CLASS_NAMES.index("velar")]).all()  # s1 shows no velar: no template


def test_the_template_pull_opens_a_voice_without_video_where_s1_opens():
    net = _net("posterior", phone_offsets_frames=(0,))
    frames = np.random.default_rng(2).normal(size=(40, 5)).astype(np.float32)
    open_class = CLASS_NAMES.index("open")
    utterance = _utterance(frames, np.array([3, 7, 11, 15]), targets=np.full((4, 3), np.nan, np.float32),
                           fap_valid=np.zeros(4, bool), phones=np.full((4, 1), open_class))  # fmt: skip
    item = to_batchable(utterance, lambda x: x, past=25, future=4, stride=2)
    templates = np.full((len(CLASS_NAMES), 3), np.nan)
    templates[open_class] = [-2.0, -2.0, 0.0]  # standardised: FAPs 4 and 5 lowered, the mouth open
    mean, std = np.array([0.0, 0.0, 0.0]), np.array([10.0, 20.0, 30.0])
    config = PhoneticTrainConfig(constraint_weight=0.0, phone_weight=0.0, template_weight=1.0)
    arguments = dict(mean=mean, std=std, lip_columns=np.array([0, 1, 2]), opening_columns=(0, 1), config=config,
                     templates=templates)  # fmt: skip
    first = batch_loss(net, [item], **arguments).template
    _minimise_batch_loss(net, item, arguments)
    assert first > 1.0
    assert batch_loss(net, [item], **arguments).template < 0.05 * first
    assert batch_loss(net, [item], **{**arguments, "templates": None}).template == 0.0


def test_a_phonetic_run_exports_as_a_default_contract_model(tmp_path):
    from speechface_training.export import export_model, from_run
    from speechface_training.features.config import feature_names, preset_config

    config = preset_config("default")
    names = feature_names(config)
    net_config = PhoneticNetConfig(
        architecture="posterior", feature_dimension=len(names), output_dimension=3, phone_offsets_frames=(-8, 0, 4)
    )
    torch.manual_seed(0)
    torch.save(PhoneticNet(net_config).state_dict(), tmp_path / "checkpoint.pt")
    run = {
        "preset": "default",
        "architecture": "posterior",
        "config": {"seed": 0},
        "model_config": asdict(net_config),
        "features": config.to_dict(),
        "feature_lookahead_s": 0.0,
        "feature_names": names,
        "normalization": {"kind": "causal", "mean": [0.0] * len(names), "std": [1.0] * len(names)},
        "timing": {"past_frames": 25, "future_frames": 4, "output_frame_rate_hz": 25.0},
        "output_faps": [3, 4, 5],
        "patterns": None,
        "smoothing_frames": 1,
        "data": {"prepared": "x", "train_clips": 1, "val_clips": 1, "augmented_copies": 0},
        "metrics": {"epochs": 1, "stopped_by": "maximum epochs"},
        "seconds": {},
    }
    (tmp_path / "run.json").write_text(json.dumps(run), encoding="utf-8")
    model, description = from_run(tmp_path, name="live-test")
    assert isinstance(model, PhoneticNet)
    _, json_path = export_model(model, description, tmp_path / "out")
    sidecar = json.loads(json_path.read_text(encoding="utf-8"))
    assert sidecar["input"]["shape"] == ["batch", 30, len(names)] and sidecar["lookaheadSeconds"] == 0.0525


def test_the_phonetic_command_refuses_a_held_out_voice(tmp_path, capsys):
    from speechface_training.cli import main

    code = main(["phonetic", "--design", "trunk", "--prepared", str(tmp_path), "--out", str(tmp_path / "run"),
                 "--voices", "kal_diphone", "flite-slt"])  # fmt: skip
    assert code == 2
    assert "flite-slt is a held-out voice" in capsys.readouterr().out


def _librispeech_folder(tmp_path, names):
    import soundfile

    from speechface_training.phones.timing import write_phone_tsv

    audio, alignments = tmp_path / "librispeech", tmp_path / "alignments"
    alignments.mkdir()
    for name in names:
        folder = audio / name.split("-")[0]
        folder.mkdir(parents=True, exist_ok=True)
        soundfile.write(str(folder / f"{name}.flac"), np.zeros(1600), 16000)
        write_phone_tsv(alignments / f"{name}.tsv", [PhoneSegment(0.0, 0.05, "SIL"), PhoneSegment(0.07, 0.1, "M")])
    return audio, alignments


def test_librispeech_train_alignments_become_a_corpus_of_audio_and_confident_phones(tmp_path):
    from speechface_training.phones.corpora import librispeech_train_corpus

    audio, alignments = _librispeech_folder(tmp_path, ["26-495-0002", "19-198-0000"])  # train speakers
    corpus = librispeech_train_corpus(audio, alignments)
    assert [path.name for path, _ in corpus] == ["19-198-0000.flac", "26-495-0002.flac"]
    assert [s.phone for s in corpus[0][1]] == ["SIL", "M"]  # the gap 0.05-0.07 s stays unknown
    assert classes_at(corpus[0][1], np.array([0.06]))[0] == UNKNOWN


def test_the_phonetic_command_refuses_librispeech_alignments_of_a_test_speaker(tmp_path, capsys):
    from speechface_training.cli import main

    audio, alignments = _librispeech_folder(tmp_path, ["19-198-0000", "40-222-0001"])  # 40: a test speaker
    code = main(["phonetic", "--design", "trunk", "--prepared", str(tmp_path), "--out", str(tmp_path / "run"),
                 "--voices", "kal_diphone", "--librispeech", str(audio),
                 "--librispeech-alignments", str(alignments)])  # fmt: skip
    assert code == 2
    assert "outside the train split (40)" in capsys.readouterr().out


def test_voice_speed_factors_replace_the_copies_speeds_and_keep_their_other_perturbations():
    from dataclasses import replace

    from speechface_training.phonetic_train import voice_augmentations_of

    drawn = voice_augmentations_of(PhoneticTrainConfig())
    chosen = voice_augmentations_of(PhoneticTrainConfig(voice_speed_factors=(1.25, 0.85)))
    assert [a.speed_factor for a in chosen] == [1.0, 1.25, 0.85]
    assert all(replace(c, speed_factor=d.speed_factor) == d for c, d in zip(chosen, drawn, strict=True))


def test_a_voice_speed_factor_count_unlike_the_copies_is_refused():
    from speechface_training.dataset import DatasetError
    from speechface_training.phonetic_train import voice_augmentations_of

    with pytest.raises(DatasetError, match="2 voice copies"):
        voice_augmentations_of(PhoneticTrainConfig(voice_speed_factors=(1.25,)))
