"""Print the package version and the feature presets and commands it provides."""

from __future__ import annotations

import argparse

from speechface_training import __version__
from speechface_training.cli import COMMAND_NAMES, Command


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    del parser  # no options


def _run(args: argparse.Namespace) -> int:
    del args
    print(f"speechface-training {__version__}")
    print("commands: " + ", ".join(COMMAND_NAMES))
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
