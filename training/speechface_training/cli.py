"""Command-line entry points: `python -m speechface_training <command> --help`.

Each command lives in `commands/<name>.py` and exposes `COMMAND`, a `Command`: its help line, a function that
adds its arguments, and a function that runs it and returns an exit code. Commands are imported only when
chosen, so `prepare` does not pay for importing torch.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
from collections.abc import Callable
from dataclasses import dataclass

from speechface_training.command_examples import example_epilog


@dataclass(frozen=True)
class Command:
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


# Add a command by writing commands/<name>.py with a `COMMAND` and naming it here; `help` is the first line
# of that module's docstring, so listing the commands imports nothing heavy.
COMMAND_NAMES: tuple[str, ...] = (
    "info",
    "prepare",
    "train",
    "export",
    "cluster",
    "evaluate",
    "golden",
    "features",
    "synthesize",
    "align",
    "closure",
    "phonetic",
)


def _command_summary(name: str) -> str:
    spec = importlib.util.find_spec(f"speechface_training.commands.{name}")
    if spec is None or spec.origin is None:
        return ""
    with open(spec.origin, encoding="utf-8") as source:
        text = source.read()
    docstring = text.split('"""')[1] if text.startswith('"""') else ""
    return docstring.strip().splitlines()[0] if docstring.strip() else ""


def build_parser(chosen: str | None = None) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m speechface_training",
        description="Train speech-to-FAP models for speechface from talking-face video.",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMAND_NAMES:
        if name == chosen:
            command: Command = importlib.import_module(f"speechface_training.commands.{name}").COMMAND
            sub = subparsers.add_parser(
                name,
                help=command.help,
                description=command.help,
                epilog=example_epilog(name),  # an example per command: command_examples.py
                formatter_class=argparse.RawDescriptionHelpFormatter,
            )
            command.add_arguments(sub)
            sub.set_defaults(run=command.run)
        else:
            subparsers.add_parser(name, help=_command_summary(name), add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    import sys

    argv = list(sys.argv[1:] if argv is None else argv)
    chosen = next((arg for arg in argv if not arg.startswith("-")), None)
    args = build_parser(chosen if chosen in COMMAND_NAMES else None).parse_args(argv)
    return int(args.run(args))
