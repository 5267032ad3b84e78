import pytest

from speechface_training.cli import main


def test_cli_without_a_command_exits_with_usage():
    with pytest.raises(SystemExit) as excinfo:
        main([])
    assert excinfo.value.code == 2


def test_info_command_prints_the_version(capsys):
    assert main(["info"]) == 0
    assert "speechface-training" in capsys.readouterr().out
