"""Progress bars are drawn on a terminal only: nothing on a redirected standard error (CI logs, pytest's capture)."""

import io
import sys

from speechface_training.progress import progress_bar, progress_shown


class FakeTerminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_is_silent_when_stderr_is_not_a_terminal(capsys):
    assert not progress_shown()
    assert list(progress_bar(range(50), desc="clips", unit="clip")) == list(range(50))
    with progress_bar(total=3, desc="prepare", unit="clip") as bar:
        bar.update(3)
    captured = capsys.readouterr()
    assert captured.err == "" and captured.out == ""


def test_progress_draws_a_bar_with_an_eta_on_a_terminal(monkeypatch):
    terminal = FakeTerminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert list(progress_bar(range(4), desc="clips", unit="clip", mininterval=0)) == [0, 1, 2, 3]
    drawn = terminal.getvalue()
    assert "clips: 100%" in drawn and "4/4 clip" in drawn
    assert "<00:00" in drawn  # elapsed<remaining: the ETA


def test_progress_asked_off_is_silent_even_on_a_terminal(monkeypatch):
    terminal = FakeTerminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    list(progress_bar(range(4), desc="clips", unit="clip", enabled=False))
    assert terminal.getvalue() == ""
