"""Where per-clip work runs: in this process (`serial`), in a pool of local worker processes (`processes`), or as
tasks of Ray (`ray`): a local Ray instance on all cores, or an existing cluster given its address.

Every engine runs a picklable `function(job) -> result` over a list of jobs and yields `(job index, result)` as
results arrive (any order but `serial`'s). Workers only compute: the driver (the caller of `run_tasks`) writes
every result, exactly as the serial path does and atomically (`atomic.py`), so a run interrupted under any engine
resumes like a serial one and a cluster's workers need no write access to the output folder. On a cluster the
workers must be able to import `speechface_training` (the same version) and read the inputs (the job's paths: a
shared file system, or the same paths on every node).

    engine = EngineSettings(kind="ray")                       # local Ray instance, all cores
    engine = EngineSettings(kind="ray", ray_address="10.0.0.5:6379")   # an existing cluster (`ray start --head`)
    for index, result in run_tasks(work, jobs, engine=engine):
        write(jobs[index], result)

Commands take `--engine serial|processes|ray`, `--workers N` and `--ray-address ADDRESS` (`add_engine_arguments`).
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

ENGINE_KINDS = ("serial", "processes", "ray")
ENGINE_ERROR_CODES = ("UNKNOWN_ENGINE", "INVALID_WORKERS", "RAY_NOT_INSTALLED", "RAY_UNREACHABLE")
# Environment of every worker: quiet MediaPipe / TensorFlow Lite logs (as prepare's process pool sets them).
WORKER_ENVIRONMENT = {"GLOG_minloglevel": "2", "TF_CPP_MIN_LOG_LEVEL": "3"}


class EngineError(RuntimeError):
    """An engine that cannot run: `code` is one of ENGINE_ERROR_CODES; the message names the problem and the fix."""

    def __init__(self, code: str, message: str) -> None:
        if code not in ENGINE_ERROR_CODES:
            raise ValueError(f"unknown engine error code {code!r}: add it to ENGINE_ERROR_CODES")
        super().__init__(f"{code}: {message}")
        self.code = code


@dataclass(frozen=True)
class EngineSettings:
    kind: str = "serial"  # one of ENGINE_KINDS
    workers: int | None = None  # processes: pool size (None = 1); ray: the local instance's CPUs (None = all cores)
    ray_address: str | None = None  # "HOST:PORT" of a running cluster's head (or "ray://HOST:PORT", "auto"); None
    # starts a local instance for the run and stops it after
    connect_timeout_s: float = 30.0  # how long to try to reach `ray_address` before RAY_UNREACHABLE

    def __post_init__(self) -> None:
        if self.kind not in ENGINE_KINDS:
            raise EngineError("UNKNOWN_ENGINE", f"engine {self.kind!r} is not one of {', '.join(ENGINE_KINDS)}")
        if self.workers is not None and self.workers < 1:
            raise EngineError("INVALID_WORKERS", f"--workers must be at least 1, got {self.workers}")
        if self.ray_address is not None and self.kind != "ray":
            raise EngineError("UNKNOWN_ENGINE", "--ray-address needs --engine ray; add it or leave the address out")

    def describe(self) -> str:
        """For logs and manifests: `serial`, `processes (2)`, `ray (local, all cores)`, `ray (10.0.0.5:6379)`."""
        if self.kind == "processes":
            return f"processes ({self.workers or 1})"
        if self.kind == "ray":
            where = self.ray_address or f"local, {self.workers or 'all'} cores"
            return f"ray ({where})"
        return "serial"


def add_engine_arguments(parser: argparse.ArgumentParser, *, workers_default: int | None = None) -> None:
    """--engine, --workers (unless the command already has it) and --ray-address."""
    parser.add_argument(
        "--engine",
        choices=ENGINE_KINDS,
        default=None,
        help="where per-clip work runs (default: serial, or processes with --workers above 1; ray: a local Ray "
        "instance on all cores, or the cluster of --ray-address)",
    )
    if not any("--workers" in action.option_strings for action in parser._actions):
        parser.add_argument(
            "--workers",
            type=int,
            default=workers_default,
            help="worker processes (processes engine), or the local Ray instance's CPUs when above 1",
        )
    parser.add_argument(
        "--ray-address",
        default=None,
        metavar="HOST:PORT",
        help="run the tasks on this running Ray cluster (its head's address, as `ray start --head` prints it); "
        "implies --engine ray",
    )


def engine_from_args(args: argparse.Namespace) -> EngineSettings:
    """The engine the command-line arguments ask for (EngineError for a contradiction)."""
    kind = args.engine or ("ray" if args.ray_address else None)
    workers = getattr(args, "workers", None)
    if kind is None:
        kind = "processes" if workers is not None and workers > 1 else "serial"
    if kind == "ray" and workers is not None and workers <= 1:
        workers = None  # a command's default of 1 worker does not shrink Ray's local instance to one core
    return EngineSettings(kind=kind, workers=workers, ray_address=args.ray_address)


def _call(task: tuple[Callable[[Any], Any], int, Any]) -> tuple[int, Any]:
    function, index, job = task
    return index, function(job)


def _worker_init() -> None:
    for name, value in WORKER_ENVIRONMENT.items():
        os.environ.setdefault(name, value)


def run_tasks(
    function: Callable[[Any], Any], jobs: Sequence[Any], *, engine: EngineSettings
) -> Iterator[tuple[int, Any]]:
    """Yield (index into `jobs`, function(job)) for every job. An exception in a job is raised here, in the driver
    (wrapped by Ray as a RayTaskError that is also an instance of the original type); closing the generator early
    (an interrupted run) stops the workers and cancels what has not run."""
    if not jobs:
        return
    if engine.kind == "ray":
        yield from _ray_results(function, jobs, engine)
    elif engine.kind == "processes" and (engine.workers or 1) > 1 and len(jobs) > 1:
        pool = multiprocessing.get_context("spawn").Pool(processes=engine.workers, initializer=_worker_init)
        try:
            yield from pool.imap_unordered(_call, [(function, index, job) for index, job in enumerate(jobs)])
        finally:
            pool.close()
            pool.join()
    else:
        for index, job in enumerate(jobs):
            yield index, function(job)


def in_order(results: Iterator[tuple[int, Any]]) -> Iterator[tuple[int, Any]]:
    """`run_tasks`'s results in job order: each as soon as it and every job before it are done."""
    waiting: dict[int, Any] = {}
    following = 0
    for index, result in results:
        waiting[index] = result
        while following in waiting:
            yield following, waiting.pop(following)
            following += 1


def _import_ray():
    try:
        import ray
    except ImportError as error:
        raise EngineError(
            "RAY_NOT_INSTALLED",
            "--engine ray needs Ray in this environment: pip install -e 'training[ray]' (or rerun "
            "scripts/setup-python.sh)",
        ) from error
    return ray


# Run in a child process, so that a head that accepts TCP but never answers as Ray (or answers slowly) costs a
# bounded wait: Ray's own client retries for minutes (measured: 40 s for one GcsClient, over 2 min for ray.init).
# A head that asks for a token has answered: ray.init brings the token (Ray's token authentication).
_GCS_PROBE = """
import sys
from ray._raylet import GcsClient
from ray.exceptions import AuthenticationError
try:
    GcsClient(address=sys.argv[1])
except AuthenticationError:
    pass
"""


def check_reachable(address: str, *, timeout_s: float) -> None:
    """RAY_UNREACHABLE unless a Ray cluster answers at `address` within about `timeout_s`: a TCP connection to
    HOST:PORT (or ray://HOST:PORT) first, then, for a head's GCS address, a Ray client in a child process killed
    at the deadline. `auto` (the cluster `ray start` recorded on this machine) is left to Ray."""
    if address == "auto":
        return
    text = address.removeprefix("ray://")
    host, _, port_text = text.rpartition(":")
    if not host or not port_text.isdigit():
        raise EngineError(
            "RAY_UNREACHABLE",
            f"--ray-address {address!r} is not HOST:PORT; give the head's address, e.g. 10.0.0.5:6379",
        )
    fix = (
        "start one there with `ray start --head`, check the address and port it printed, or leave --ray-address "
        "out for a local instance"
    )
    deadline = time.monotonic() + timeout_s
    try:
        with socket.create_connection((host.strip("[]"), int(port_text)), timeout=timeout_s):
            pass
    except OSError as error:
        raise EngineError("RAY_UNREACHABLE", f"nothing answers at {address} ({error}); {fix}") from error
    if address.startswith("ray://"):
        return
    try:
        probe = subprocess.run(
            [sys.executable, "-c", _GCS_PROBE, text],
            capture_output=True,
            text=True,
            timeout=max(deadline - time.monotonic(), 1.0),
        )
    except subprocess.TimeoutExpired as error:
        raise EngineError(
            "RAY_UNREACHABLE", f"{address} accepts connections but no Ray head answered within {timeout_s:g} s; {fix}"
        ) from error
    if probe.returncode != 0:
        reason = (probe.stderr.strip().splitlines() or ["no reason given"])[-1]
        raise EngineError("RAY_UNREACHABLE", f"no Ray head answers at {address} ({reason}); {fix}")


def _use_token_if_present() -> None:
    """Join a cluster that uses Ray's token authentication when this machine holds its token (RAY_AUTH_TOKEN,
    RAY_AUTH_TOKEN_PATH or ~/.ray/auth_token) and RAY_AUTH_MODE is unset: a local instance turns tokens on by
    itself, but a driver joining a cluster stays in mode `disabled` and is refused."""
    try:
        from ray._private.authentication.authentication_token_setup import (
            maybe_enable_token_auth_if_token_available,
        )
    except ImportError:  # another Ray version: RAY_AUTH_MODE=token in the environment does the same
        return
    maybe_enable_token_auth_if_token_available(warn_if_disabled=False)


def _start_ray(ray, engine: EngineSettings) -> None:
    environment = {"env_vars": dict(WORKER_ENVIRONMENT)}
    if engine.ray_address is not None:
        check_reachable(engine.ray_address, timeout_s=engine.connect_timeout_s)
        _use_token_if_present()
        try:
            ray.init(address=engine.ray_address, runtime_env=environment, log_to_driver=False)
        except (ConnectionError, TimeoutError, RuntimeError) as error:
            raise EngineError(
                "RAY_UNREACHABLE",
                f"Ray could not join the cluster at {engine.ray_address} ({error}); check that `ray status` "
                "there answers and that this Ray version is the cluster's",
            ) from error
    else:
        ray.init(  # "local": a new instance, even where `ray start` left a cluster running on this machine
            address="local",
            num_cpus=engine.workers,
            include_dashboard=False,
            runtime_env=environment,
            log_to_driver=False,
        )


_REMOTE_CALL = None


def _ray_results(function, jobs, engine: EngineSettings) -> Iterator[tuple[int, Any]]:
    global _REMOTE_CALL
    ray = _import_ray()
    started_here = not ray.is_initialized()
    if started_here:
        _start_ray(ray, engine)
    pending: list = []
    try:
        if _REMOTE_CALL is None:
            _REMOTE_CALL = ray.remote(num_cpus=1)(_call)
        pending = [_REMOTE_CALL.remote((function, index, job)) for index, job in enumerate(jobs)]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for reference in done:
                yield ray.get(reference)
    finally:
        for reference in pending:
            ray.cancel(reference, force=True)
        if started_here:
            ray.shutdown()
