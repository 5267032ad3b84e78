"""The engine module without a Ray instance: serial and process-pool results, argument rules, typed errors, and
a `--ray-address` that cannot be reached failing fast with RAY_UNREACHABLE (no Ray instance is started)."""

import argparse
import contextlib
import io
import socket
from pathlib import Path

import pytest

from speechface_training.cli import main
from speechface_training.engine import (
    EngineError,
    EngineSettings,
    add_engine_arguments,
    engine_from_args,
    run_tasks,
)

CLIP = Path(__file__).parent / "fixtures" / "grid-s1-bbaf2n.mp4"


def _square(value: int) -> int:
    return value * value


def _closed_port() -> int:
    """A local TCP port nothing listens on (bound, then closed)."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_serial_and_process_pool_give_every_jobs_result_under_its_index():
    jobs = [3, 1, 4, 1, 5]
    serial = list(run_tasks(_square, jobs, engine=EngineSettings()))
    pooled = dict(run_tasks(_square, jobs, engine=EngineSettings(kind="processes", workers=2)))
    assert serial == [(0, 9), (1, 1), (2, 16), (3, 1), (4, 25)]
    assert pooled == dict(serial)


def test_the_command_line_default_is_serial_and_more_workers_mean_a_process_pool():
    parser = argparse.ArgumentParser()
    parser.add_argument("--workers", type=int, default=1)
    add_engine_arguments(parser)
    assert engine_from_args(parser.parse_args([])).kind == "serial"
    assert engine_from_args(parser.parse_args(["--workers", "2"])) == EngineSettings(kind="processes", workers=2)
    ray = engine_from_args(parser.parse_args(["--engine", "ray"]))
    assert (ray.kind, ray.workers) == ("ray", None), "the default of 1 worker leaves Ray on all cores"
    clustered = engine_from_args(parser.parse_args(["--ray-address", "10.0.0.5:6379"]))
    assert (clustered.kind, clustered.ray_address) == ("ray", "10.0.0.5:6379")


def test_a_ray_address_with_another_engine_is_refused_with_a_code():
    with pytest.raises(EngineError) as caught:
        EngineSettings(kind="processes", ray_address="10.0.0.5:6379")
    assert caught.value.code == "UNKNOWN_ENGINE" and "--engine ray" in str(caught.value)


def test_an_address_where_nothing_listens_raises_ray_unreachable_naming_the_fix():
    engine = EngineSettings(kind="ray", ray_address=f"127.0.0.1:{_closed_port()}", connect_timeout_s=5)
    with pytest.raises(EngineError) as caught:
        list(run_tasks(_square, [1], engine=engine))
    assert caught.value.code == "RAY_UNREACHABLE"
    assert "ray start --head" in str(caught.value)


def test_an_address_that_accepts_but_is_no_ray_head_fails_at_the_deadline_not_after_ray_retries():
    with socket.socket() as silent:  # accepts TCP connections (the backlog) and never says a word
        silent.bind(("127.0.0.1", 0))
        silent.listen(8)
        address = f"127.0.0.1:{silent.getsockname()[1]}"
        with pytest.raises(EngineError) as caught:
            list(run_tasks(_square, [1], engine=EngineSettings(kind="ray", ray_address=address, connect_timeout_s=3)))
    assert caught.value.code == "RAY_UNREACHABLE"
    assert "no Ray head answered within 3 s" in str(caught.value)


def test_prepare_with_an_unreachable_ray_address_exits_2_and_says_why(tmp_path):
    videos = tmp_path / "videos"
    videos.mkdir()
    (videos / "clip.mp4").write_bytes(CLIP.read_bytes())
    errors = io.StringIO()
    with contextlib.redirect_stderr(errors):
        status = main(
            ["prepare", "--videos", str(videos), "--out", str(tmp_path / "out"), "--no-progress"]
            + ["--ray-address", f"127.0.0.1:{_closed_port()}"]
        )
    assert status == 2
    assert "RAY_UNREACHABLE" in errors.getvalue()
    assert not (tmp_path / "out" / "clips" / "clip.npz").exists()
