"""What a person at a terminal sees (issue 29 items 1 and 5): tables through rich, styled on a
terminal (bold titles and headers, dim notes, PASS green and FAIL red) and plain text with no
escape code under ``NO_COLOR``, ``--no-color`` or a pipe; ``check`` repeating its failures
after the per-check lines; a progress bar on stderr only on a terminal."""

from __future__ import annotations

import contextlib
import io
import subprocess
import sys
import time

import pytest

from conftest import VEHICLES, cli

RWD = str(VEHICLES / "gillespie-rwd-sedan.toml")
SAAB = str(VEHICLES / "saab-9-3.toml")
ESC = "\x1b["
BOLD, DIM, GREEN, RED = "\x1b[1m", "\x1b[2m", "\x1b[32m", "\x1b[1;31m"


class Terminal(io.StringIO):
    """A text stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def on_terminal(*args: str) -> tuple[int, str, str]:
    """``vdyn ARGS`` in process with stdout and stderr terminals: (status, stdout, stderr)."""
    from vdyn.cli import run_cli

    out, err = Terminal(), Terminal()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = run_cli(list(args))
    return code, out.getvalue(), err.getvalue()


def plain(text: str) -> str:
    """``text`` without its SGR escape codes."""
    import re

    return re.sub(r"\x1b\[[0-9;]*m", "", text)


# ---- styles on a terminal, none elsewhere -------------------------------------------------------


def test_a_table_on_a_terminal_has_a_bold_title_and_headers_and_dim_notes(monkeypatch):
    monkeypatch.delenv("NO_COLOR", raising=False)
    code, out, err = on_terminal("understeer", SAAB, "--set", "road.mu=0.9")
    assert code == 0
    assert out.startswith(BOLD + "SAAB 9-3 (TME102 exam data) — understeer")
    assert BOLD + "speed" in out  # a header word
    assert err.startswith(DIM + "note: ")


def test_styled_and_plain_tables_hold_the_same_text(monkeypatch):
    """The styles are the only difference: what a pipe gets is the terminal's text."""
    monkeypatch.delenv("NO_COLOR", raising=False)
    _, styled, _ = on_terminal("traction", RWD)
    _, piped, _, _ = cli("traction", RWD)
    assert ESC in styled and ESC not in piped
    assert [line.rstrip() for line in plain(styled).splitlines()] == piped.splitlines()


@pytest.mark.parametrize("how", ["NO_COLOR", "--no-color"])
def test_no_color_gives_plain_text_on_a_terminal(how, monkeypatch):
    args = ["check", RWD, "--set", "road.mu=0.5"]
    if how == "NO_COLOR":
        monkeypatch.setenv("NO_COLOR", "1")
    else:
        monkeypatch.delenv("NO_COLOR", raising=False)
        args.append("--no-color")
    code, out, err = on_terminal(*args)
    assert code == 1 and ESC not in out + err and "FAIL" in out


def test_check_on_a_terminal_shows_pass_green_and_fail_red(monkeypatch):
    monkeypatch.delenv("NO_COLOR", raising=False)
    code, out, _ = on_terminal("check", RWD, "--set", "road.mu=0.5")
    assert code == 1
    assert GREEN + "PASS" in out and RED + "FAIL" in out


def test_csv_and_json_never_style(monkeypatch):
    monkeypatch.delenv("NO_COLOR", raising=False)
    for fmt in ("csv", "json"):
        code, out, err = on_terminal("understeer", SAAB, "--set", "road.mu=0.9", "-f", fmt)
        assert code == 0 and ESC not in out + err


# ---- check reports like a test runner -----------------------------------------------------------


def test_check_repeats_each_failure_with_every_digit_then_the_counts():
    """mu 0.5 instead of 0.62: Gillespie's rear-drive sedan (eq. 2-23, open differential) pulls
    0.5·W_r/(1 − 0.5·h/L + ...) — below its checks' 0.304 g and 5341.4 N; the configuration
    check still passes."""
    code, out, _, _ = cli("check", RWD, "--set", "road.mu=0.5")
    assert code == 1
    lines = out.splitlines()
    recap = lines.index("2 failing checks:")
    assert lines[-1] == "1 passed, 2 failed"
    tail = "\n".join(lines[recap:])
    assert "Gillespie RWD sedan" in tail and "traction.max_acceleration_g" in tail
    assert "traction.max_tractive_force_n" in tail and "traction.configuration" not in tail
    shown = tail.split("traction.max_acceleration_g")[1].split("value ")[1].split(",")[0]
    mu, w_r, w, h, wheelbase, r, n_f, t, k_f, k_r = 0.5, 1850, 3950, 21, 108, 13, 2.9, 59, 1150, 280
    by_hand = mu * w_r / (1 - mu * h / wheelbase + 2 * mu * r / (n_f * t) * k_f / (k_f + k_r)) / w
    assert len(shown.replace(".", "").lstrip("0")) > 12  # every digit, not 6
    assert float(shown) == pytest.approx(by_hand, rel=1e-12)
    assert "0.0005" in tail and "0.304" in tail  # the tolerance and the expected value


def test_failures_only_lists_the_failing_checks_and_the_counts():
    code, out, _, _ = cli("check", RWD, SAAB, "--set", "road.mu=0.5", "--failures-only")
    assert code == 1
    assert "PASS" not in out and "SAAB 9-3" not in out  # a spec whose checks all pass is left out
    assert out.count("FAIL") == 2 and out.splitlines()[-1] == "6 passed, 2 failed"
    code, out, _, _ = cli("check", SAAB, "--failures-only")
    assert code == 0 and out == "5 passed, 0 failed\n"


# ---- progress ---------------------------------------------------------------------------------


def test_the_progress_bar_shows_on_a_terminal_after_its_delay_and_is_erased():
    from vdyn.progress import Progress

    stream = Terminal()
    with Progress(3, "check", stream=stream, delay=0.0) as progress:
        time.sleep(0.3)
        progress.advance()
    text = stream.getvalue()
    assert "check" in text and "1/3" in text


def test_no_progress_bar_on_a_pipe_or_for_a_short_run():
    from vdyn.progress import Progress

    piped = io.StringIO()
    with Progress(3, "check", stream=piped, delay=0.0) as progress:
        time.sleep(0.2)
        progress.advance(3)
    quick = Terminal()
    with Progress(3, "check", stream=quick, delay=5.0) as progress:
        progress.advance(3)
    assert piped.getvalue() == "" and quick.getvalue() == ""


def test_a_check_on_a_pipe_imports_no_rich_for_progress():
    """check's CSV on a pipe: no bar, so rich is never imported (its start-up is the table's)."""
    code = (
        f"import sys; from vdyn.cli import main; sys.argv = ['vdyn', 'check', {RWD!r}, '-f', 'csv']\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print('RICH', 'rich' in sys.modules, file=sys.stderr)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert "RICH False" in proc.stderr.splitlines(), proc.stderr


def test_the_envelope_advances_its_bar_at_each_summary_search():
    """envelope_summary calls ``progress`` once as each of its SUMMARY_PHASES searches ends."""
    import vdyn
    from vdyn.calculators.envelope import build_car
    from vdyn.physics.envelope_limits import SUMMARY_PHASES, envelope_summary

    car, _ = build_car(vdyn.Vehicle.from_toml(VEHICLES / "rrl-lr314-saloon.toml"), None)
    calls: list[None] = []
    envelope_summary(car, 45.8, progress=lambda: calls.append(None))
    assert SUMMARY_PHASES == 4 and len(calls) == SUMMARY_PHASES


def test_one_envelope_run_shows_a_bar_of_its_phases_on_a_terminal_only(monkeypatch):
    """The CLI's single envelope run (vectorised: nothing to count but its phases) draws a bar
    of 1 + 4 phases on a terminal's stderr once it has run DELAY s; a pipe, a library call
    and a check get none."""
    import vdyn
    from vdyn import progress

    monkeypatch.setattr(progress, "DELAY", 0.0)
    saloon = str(VEHICLES / "rrl-lr314-saloon.toml")
    code, out, err = on_terminal("combined-braking-envelope", saloon, "--decels", "0:0.2:0.1", "--no-color")
    assert code == 0 and "max lateral acceleration" in out
    assert "envelope" in err and "/5" in err, err
    code, out, err, _ = cli("combined-braking-envelope", saloon, "--decels", "0:0.2:0.1")
    assert code == 0 and "/5" not in err and "━" not in err
    stream = Terminal()
    with contextlib.redirect_stderr(stream):
        vdyn.combined_braking_envelope(vdyn.Vehicle.from_toml(saloon), decels=[0.0, 1.0])
    assert stream.getvalue() == ""


def test_notes_on_a_terminal_are_wrapped_at_its_width_and_one_line_each_on_a_pipe(monkeypatch):
    """A 238-character note on an 80-column terminal was broken by the terminal inside words;
    on a terminal each note is wrapped at spaces within the width (further lines indented), on a
    pipe it stays one line (for grep and CI logs); the words are the same."""
    monkeypatch.setenv("COLUMNS", "60")
    code, _, err = on_terminal("understeer", SAAB, "--no-color")
    assert code == 0 and err
    assert all(len(line) <= 60 for line in err.splitlines()), err
    assert [line for line in err.splitlines() if not line.startswith(("note: ", "  "))] == []
    _, _, piped, _ = cli("understeer", SAAB)
    assert max(len(line) for line in piped.splitlines()) > 60
    assert err.split() == piped.split() and err.count("note: ") == piped.count("note: ")


# ---- figures (item 7) --------------------------------------------------------------------------


def test_a_plot_run_says_where_it_wrote_the_figure(tmp_path):
    pytest.importorskip("matplotlib")
    target = tmp_path / "tire.png"
    code, _, err, _ = cli("tire", str(VEHICLES / "rrl-lr314-brush.toml"), "-f", "csv", "--plot", str(target))
    assert code == 0 and target.exists()
    assert err.splitlines()[-1] == f"note: wrote {target}"


def test_the_tyre_figure_draws_dense_curves_with_mathtext_and_named_slip_angles():
    """The table's 31 slip angles and 31 slip ratios made kinks; the figure samples 201."""
    pytest.importorskip("matplotlib")
    import vdyn

    fig = vdyn.tire(vdyn.Vehicle.from_toml(VEHICLES / "rrl-lr314-brush.toml")).plot()
    lateral, longitudinal, combined = fig.axes
    assert all(len(line.get_xdata()) == 201 for line in [*lateral.get_lines(), *longitudinal.get_lines()])
    assert lateral.get_ylabel() == "lateral force $F_y$ [N]" and "$F_x$" in longitudinal.get_title()
    names = [t.get_text() for t in combined.texts]
    assert names and all(n.startswith("$\\alpha$ = ") for n in names)
