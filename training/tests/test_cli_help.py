"""Every command's --help ends with an example, and the example is a valid invocation of that command."""

import re
import shlex

import pytest

from speechface_training.cli import COMMAND_NAMES, build_parser, main
from speechface_training.command_examples import EXAMPLES, PROG


@pytest.mark.parametrize("name", COMMAND_NAMES)
def test_the_help_of_every_command_ends_with_an_example_line(name, capsys):
    with pytest.raises(SystemExit) as excinfo:
        main([name, "--help"])
    assert excinfo.value.code == 0
    help_text = capsys.readouterr().out
    assert "\nExample:\n" in help_text
    assert re.search(rf"^  (nice -n 10 )?{re.escape(PROG)} {name}\b", help_text, re.MULTILINE)


@pytest.mark.parametrize("name", COMMAND_NAMES)
def test_every_example_parses_as_its_command(name):
    for line in EXAMPLES[name]:
        words = shlex.split(line.removeprefix("nice -n 10 ").removeprefix(PROG + " "))
        assert words[0] == name
        build_parser(name).parse_args(words)  # exits (SystemExit 2) on an unknown or missing option
