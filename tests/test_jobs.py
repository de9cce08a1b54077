"""``--jobs N`` (issue 27, item 5): ``check``, ``snapshot`` and point-by-point sweeps in worker
processes give the serial run's output, order, exit status and JUnit file byte for byte,
report a worker's errors as the serial run does, and stop at once on Ctrl-C.

Most tests use light specs and make the pool start whatever the estimate says
(:func:`force_workers`: the start-up cost taken as zero), so they test the workers without
waiting for heavy ones; one test runs the bundled vehicles as they are.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import ROOT, VDYN, VEHICLES, cli
from vdyn import executor, work

RWD = str(VEHICLES / "gillespie-rwd-sedan.toml")
SAAB = str(VEHICLES / "saab-9-3.toml")
COURSE = str(VEHICLES / "bma4723-course-car.toml")
LIGHT = sorted(
    str(p)
    for p in VEHICLES.glob("*.toml")
    if not p.name.startswith("rrl-lr314")  # the heavy ones: the envelope and .tir handling
)


@pytest.fixture
def pools(monkeypatch):
    """The number of workers of each ordered_map (0: serial), as decided."""
    started: list[int] = []
    real = executor.workers_for

    def workers_for(jobs, weights):
        started.append(real(jobs, weights))
        return started[-1]

    monkeypatch.setattr(executor, "workers_for", workers_for)
    return started


@pytest.fixture
def force_workers(monkeypatch, pools):
    """Start the pool for any run of two items or more (the start-up cost taken as zero, and
    any gain enough: one item may outweigh the rest, as SAAB's handling-diagram checks do)."""
    monkeypatch.setattr(work, "WORKER_START", 0.0)
    monkeypatch.setattr(executor, "MIN_CHUNK_MS", 0.0)
    monkeypatch.setattr(executor, "PARALLEL_GAIN", float("inf"))
    return pools


def run_both(tmp_path: Path, *args: str, junit: bool = False, stdin: str | None = None):
    """(status, stdout, stderr, JUnit bytes) of the command with --jobs 1 and with --jobs 2."""
    out = []
    for jobs in ("1", "2"):
        extra = ["--junit", str(tmp_path / f"j{jobs}.xml")] if junit else []
        code, stdout, stderr, _ = cli(*args, *extra, "--jobs", jobs, stdin=stdin)
        xml = (tmp_path / f"j{jobs}.xml").read_bytes() if junit else b""
        out.append((code, stdout, stderr, xml))
    return out


def mixed_specs(tmp_path: Path) -> list[str]:
    """Good specs, one that fails a check, one that does not load, one with a bad metric and
    one with a bad option: every kind of outcome of a check run."""
    failing = tmp_path / "failing.toml"
    failing.write_text(Path(RWD).read_text() + '\n[[checks]]\nmetric = "traction.mu"\nvalue = 0.5\n')
    broken = tmp_path / "broken.toml"
    broken.write_text('vdyn = 1\nname = "x"\n[mass]\ncg_height = "-1 m"\n')
    metric = tmp_path / "metric.toml"
    metric.write_text(Path(SAAB).read_text() + '\n[[checks]]\nmetric = "traction.no_such_key"\nmin = 0\n')
    option = tmp_path / "option.toml"
    option.write_text(
        Path(RWD).read_text() + '\n[[checks]]\nmetric = "traction.mu"\noptions = { mu = "lots" }\nvalue = 0.8\n'
    )
    return [LIGHT[0], str(failing), str(broken), LIGHT[1], str(metric), str(tmp_path / "missing.toml"), str(option)]


def test_check_of_a_mix_with_bad_specs_is_the_serial_run(tmp_path, force_workers):
    specs = mixed_specs(tmp_path)
    serial, parallel = run_both(tmp_path, "check", *specs, junit=True)  # (CSV: the property below)
    assert force_workers[-1] == 2  # the second run really used two workers
    assert serial == parallel
    assert serial[0] == 2 and "FAIL" in serial[1] and "broken.toml" in serial[2]


def test_check_with_a_baseline_and_stdin_is_the_serial_run(tmp_path, force_workers):
    baseline = tmp_path / "baseline.toml"
    code, text, err, _ = cli("snapshot", RWD, COURSE, "--jobs", "1")
    assert code == 0, err
    baseline.write_text(text)
    spec = Path(SAAB).read_text()
    serial, parallel = run_both(
        tmp_path, "check", RWD, "-", COURSE, "--baseline", str(baseline), junit=True, stdin=spec
    )
    assert force_workers[-1] == 2
    assert serial == parallel and serial[0] == 0


def test_check_of_the_bundled_vehicles_in_parallel_is_the_serial_run(tmp_path, force_workers):
    specs = sorted(str(p) for p in VEHICLES.glob("*.toml"))
    serial, parallel = run_both(tmp_path, "check", *specs, junit=True)
    assert force_workers == [0, 2]
    assert serial == parallel and serial[0] == 0


def test_small_runs_stay_serial():
    """Worker start-up must not make a small run slower: one item, or estimated work below
    what the workers cost, runs in this process."""
    assert executor.workers_for(8, [10_000.0]) == 0  # one spec
    assert executor.workers_for(2, [5.0] * 20) == 0  # 100 ms of light specs
    assert executor.workers_for(1, [1000.0] * 20) == 0  # --jobs 1
    assert executor.workers_for(2, [1000.0] * 20) == 2
    assert executor.workers_for(8, [2000.0, 2000.0]) == 2  # no more workers than chunks
    assert executor.workers_for(2, [2000.0, 50.0]) == 0  # one spec is most of the work
    # four copies of the bundled vehicles' checks (as the benchmark's 100 specs): two workers
    from vdyn.checks import _check_work
    from vdyn.spec.loader import load_spec

    loaded = [load_spec(str(p)) for p in sorted(VEHICLES.glob("*.toml"))]
    assert executor.workers_for(2, [_check_work(s, s.checks, 30.0) for s in loaded] * 4) == 2


def test_snapshot_in_parallel_is_the_serial_run(tmp_path, force_workers):
    serial, parallel = run_both(tmp_path, "snapshot", *LIGHT[:5])
    assert force_workers[-1] == 2
    assert serial == parallel and serial[0] == 0 and serial[1].count("[[checks]]") > 20


def test_snapshot_stops_at_the_first_bad_spec_as_serially(tmp_path, force_workers):
    broken = tmp_path / "broken.toml"
    broken.write_text('vdyn = 1\nname = "x"\n[mass]\ncg_height = "-1 m"\n')
    serial, parallel = run_both(tmp_path, "snapshot", RWD, str(broken), RWD, "--commands", "traction")
    assert serial == parallel and serial[0] == 2 and "broken.toml" in serial[2] and serial[1] == ""


@pytest.mark.parametrize(
    "args",
    [
        # validated at the grid's corners: each point built from them
        ("handling-diagram", SAAB, "--sweep", "mass.cg_height=0.4:0.6:0.02", "-f", "csv"),
        ("handling-diagram", SAAB, RWD, "--sweep", "road.mu=0.5,0.9", "-f", "json"),
        # validated point by point (not a plain quantity), with a point that does not validate
        ("understeer", SAAB, RWD, "--sweep", "road.grade=0.1,0.2,5,0.3", "-f", "table"),
        ("transient", SAAB, "--sweep", "road.grade=0:0.05:0.01", "--sweep", "road.mu=0.5,0.9", "-f", "csv"),
    ],
)
def test_point_by_point_sweeps_in_parallel_are_the_serial_run(tmp_path, force_workers, args):
    serial, parallel = run_both(tmp_path, *args)
    assert force_workers[-1] == 2
    assert serial == parallel


def test_a_bad_point_stops_its_spec_and_not_the_others(tmp_path, force_workers):
    """The rows before a bad point, its message, then the next spec: as the serial loop."""
    args = ("transient", SAAB, SAAB, "--sweep", "road.grade=0.01,0.02,7,0.03", "-f", "csv")
    serial, parallel = run_both(tmp_path, *args)
    assert serial == parallel and serial[0] == 2
    assert serial[1].count("\n") == 1 + 2 * 2 * 20 and serial[2].count("road.grade") == 2


class BrokenSpec:
    """A spec whose vehicle cannot be built (a bug's stand-in: AttributeError in the worker)."""

    def __init__(self, spec):
        self.name, self.checks = spec.name, spec.checks

    def __getattr__(self, name):
        raise AttributeError(f"no {name} here")


def test_a_bug_in_a_worker_is_reported_as_serially(tmp_path, force_workers, monkeypatch):
    """Exit 3 with the same one line, and the same JUnit file, whichever process hit it."""
    from vdyn import checks
    from vdyn.spec.loader import LoadedSpec

    real = checks.load_spec

    def load_spec(source, overrides=None):
        loaded = real(source, overrides)
        return LoadedSpec(BrokenSpec(loaded.spec), source) if source == LIGHT[2] else loaded

    monkeypatch.setattr(checks, "load_spec", load_spec)
    serial, parallel = run_both(tmp_path, "check", *LIGHT[:4], junit=True)
    assert force_workers[-1] == 2
    assert serial == parallel
    assert serial[0] == 3 and "vdyn: internal error: AttributeError: no " in serial[2]


def boom(shared, item):
    import warnings

    if item == 3:
        raise ZeroDivisionError(f"item {item} of {shared}")
    if item == 4:
        raise Unpicklable(lambda: None)
    if item == 5:
        from vdyn.errors import OptionError

        raise OptionError("radius", "a bad radius")
    warnings.warn(f"warned at {item}", UserWarning, stacklevel=1)
    return item * 10


class Unpicklable(Exception):
    """An exception that cannot be sent back as it is (it holds a lambda)."""

    def __init__(self, f):
        super().__init__("cannot travel")
        self.f = f


@pytest.mark.parametrize("jobs", [1, 2])
def test_ordered_map_returns_raises_and_warns_as_the_serial_loop(jobs, monkeypatch):
    """Values in order, each exception at its item (its class and message kept, even one that
    cannot be pickled), each warning shown when its item's result is read."""
    import warnings

    monkeypatch.setattr(work, "WORKER_START", 0.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")  # (the workers take the filters of the pool's start)
        with executor.ordered_map(boom, list(range(7)), jobs=jobs, weights=[100.0] * 7, shared="the run") as outcomes:
            seen = []
            for outcome in outcomes:
                try:
                    seen.append(outcome.result())
                except Exception as exc:
                    seen.append((type(exc).__name__, str(exc)))
    assert seen == [
        0,
        10,
        20,
        ("ZeroDivisionError", "item 3 of the run"),
        ("Unpicklable", "cannot travel"),
        ("OptionError", "vdyn: --radius: a bad radius"),
        60,
    ]
    assert [str(w.message) for w in caught] == ["warned at 0", "warned at 1", "warned at 2", "warned at 6"]


@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.sampled_from(range(7)), min_size=2, max_size=7))
def test_any_subset_and_order_of_specs_checks_as_serially(tmp_path, force_workers, picks):
    """A property over random subsets and orders (repeats included) of the mixed specs."""
    pool = mixed_specs(tmp_path)
    specs = [pool[i] for i in picks]
    serial, parallel = run_both(tmp_path, "check", *specs, "-f", "csv", junit=True)
    assert serial == parallel


def test_jobs_option_is_checked():
    for bad, expected in (("0", "out of range"), ("two", "not a whole number"), ("1.5", "not a whole number")):
        code, _, err, _ = cli("check", RWD, "--jobs", bad)
        assert code == 2 and f"vdyn: --jobs: {expected}" in err
    code, _, err, _ = cli("traction", RWD, "--jobs", "-1")
    assert code == 2 and "vdyn: --jobs: out of range" in err
    assert executor.parse_jobs(None) == executor.cpu_count() >= 1


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def _group_members(pgid: int) -> list[int]:
    """The processes of the process group ``pgid`` (Linux's /proc: field 5 of ``stat``)."""
    members = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[2]) == pgid:
                members.append(int(entry.name))
    return members


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process group from /proc")
def test_ctrl_c_exits_130_at_once_and_leaves_no_process(tmp_path):
    """SIGINT to the process group (a terminal's Ctrl-C) while workers run heavy specs."""
    heavy = []
    for i in range(8):
        heavy.append(tmp_path / f"tir-{i}.toml")
        heavy[-1].write_text((VEHICLES / "rrl-lr314-saloon-tir.toml").read_text())
    (tmp_path / "tyres").symlink_to(VEHICLES / "tyres")
    proc = subprocess.Popen(
        [str(VDYN), "check", *map(str, heavy), "--jobs", "2", "--junit", str(tmp_path / "j.xml")],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    # the pool is running: its workers are in the run's process group (a fixed wait was too
    # short on a loaded machine: the signal came during the imports, before --junit's file)
    deadline = time.monotonic() + 30
    while len(_group_members(proc.pid)) < 3 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert proc.poll() is None
    assert len(_group_members(proc.pid)) >= 3, "no workers started"
    os.killpg(proc.pid, signal.SIGINT)
    start = time.monotonic()
    _, err = proc.communicate(timeout=10)
    assert proc.returncode == 130, err
    assert time.monotonic() - start < 3
    deadline = time.monotonic() + 5
    while _group_alive(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _group_alive(proc.pid), "a worker process outlived the run"
    assert b"vdyn: check: interrupted" in (tmp_path / "j.xml").read_bytes()


def test_a_host_without_an_importable_main_runs_serially(monkeypatch):
    """A program read from stdin (``python -``): its workers could not set up ``__main__``."""
    import sys

    main = sys.modules["__main__"]
    monkeypatch.setattr(main, "__spec__", None, raising=False)
    monkeypatch.setattr(main, "__file__", "<stdin>", raising=False)
    assert executor.workers_for(2, [1000.0] * 20) == 0
    monkeypatch.setattr(main, "__file__", __file__)
    assert executor.workers_for(2, [1000.0] * 20) == 2
