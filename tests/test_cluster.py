"""``--scheduler ADDRESS`` (issue 32): ``check``, ``snapshot`` and sweeps on a Dask cluster (a
LocalCluster of two worker processes here) give the serial run's output, exit status and
JUnit file byte for byte; the tasks carry their specs and ``.tir`` files; a worker killed
mid-run is retried and the result is complete and identical, and a task the cluster keeps
losing fails the run with one line and no output.

Skipped, saying why, only where dask.distributed is not installed (the dask extra).
"""

from __future__ import annotations

import os
import shutil
import signal
import threading
import time
from pathlib import Path

import pytest

distributed = pytest.importorskip(
    "distributed", reason="dask.distributed is not installed (the dask extra: pip install 'vdyn[dask]')"
)

from conftest import VEHICLES, cli  # noqa: E402
from test_jobs import LIGHT, RWD, SAAB, mixed_specs  # noqa: E402

SALOON = str(VEHICLES / "rrl-lr314-saloon.toml")
TIR = VEHICLES / "rrl-lr314-saloon-tir.toml"


@pytest.fixture(scope="module")
def cluster():
    """A LocalCluster of two single-thread worker processes (its scheduler in this process,
    where a task lost twice is given up: ``allowed-failures`` 1), and a client to watch it."""
    import dask

    with dask.config.set(
        {"distributed.scheduler.allowed-failures": 1, "distributed.worker.multiprocessing-method": "forkserver"}
    ):
        with distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0", scheduler_port=0
        ) as local:
            with distributed.Client(local, set_as_default=False) as client:
                yield local.scheduler_address, client


def both(address: str, tmp_path: Path, *args: str, junit: bool = False, stdin: str | None = None):
    """(status, stdout, stderr, JUnit bytes) of the command serially and on the cluster."""
    out = []
    for how in (["--jobs", "1"], ["--scheduler", address]):
        xml = tmp_path / f"{how[0][2:]}.xml"
        extra = ["--junit", str(xml)] if junit else []
        code, stdout, stderr, _ = cli(*args, *how, *extra, stdin=stdin)
        out.append((code, stdout, stderr, xml.read_bytes() if junit else b""))
    return out


def test_check_of_a_mix_with_bad_specs_on_the_cluster_is_the_serial_run(cluster, tmp_path):
    serial, dask_run = both(cluster[0], tmp_path, "check", *mixed_specs(tmp_path), "-f", "csv", junit=True)
    assert serial == dask_run
    assert serial[0] == 2 and "FAIL" in serial[1] and "broken.toml" in serial[2]


def test_check_over_a_sample_table_on_the_cluster_is_the_serial_run(cluster, tmp_path):
    table = tmp_path / "variants.csv"
    code, _, err, _ = cli(
        "sample", RWD, "--vary", "mass.cg_height=0.3:0.7", "--n", "3", "--method", "grid", "-o", table
    )
    assert code == 0, err
    serial, dask_run = both(cluster[0], tmp_path, "check", RWD, SAAB, "--sweep-file", str(table), junit=True)
    assert serial == dask_run and serial[0] == 1 and f"{RWD}#3" in serial[1]


def test_snapshot_on_the_cluster_is_the_serial_run(cluster, tmp_path):
    serial, dask_run = both(cluster[0], tmp_path, "snapshot", *LIGHT[:4])
    assert serial == dask_run and serial[0] == 0 and serial[1].count("[[checks]]") > 20


def test_a_sweep_with_a_bad_point_on_the_cluster_is_the_serial_run(cluster, tmp_path):
    """Validated point by point (a list value), one point refused: the points before it, its
    error, and the next spec's points, as serially."""
    args = ("understeer", SAAB, RWD, "--sweep", "mass.cg_height=0.5 m,-1 m,0.6 m", "-f", "json")
    serial, dask_run = both(cluster[0], tmp_path, *args)
    assert serial == dask_run and serial[0] == 2 and "mass.cg_height" in serial[2]


def test_an_envelope_study_over_a_sample_table_on_the_cluster_is_the_serial_run(cluster, tmp_path):
    """vdyn sample's Latin hypercube, then the envelope at every variant (point by point: the
    envelope has no array form), serially, with --jobs 2 and on the cluster."""
    table = tmp_path / "variants.csv"
    code, _, err, _ = cli(
        "sample", SALOON, "--vary", "mass.cg_height=18:24 in", "--vary", "road.mu=0.6:1.0", "--n", "4", "-o", table
    )
    assert code == 0, err
    args = ("combined-braking-envelope", SALOON, "--sweep-file", str(table), "--decels", "0:0.3:0.1", "-f", "csv")
    runs = [cli(*args, *how)[:3] for how in (["--jobs", "1"], ["--jobs", "2"], ["--scheduler", cluster[0]])]
    assert runs[0] == runs[1] == runs[2] and runs[0][0] == 0
    assert len(runs[0][1].splitlines()) == 1 + 4 * 4


def test_the_tasks_carry_their_tir_files(cluster, tmp_path, monkeypatch):
    """A spec named relative to this directory, its .tir relative to the spec: the workers
    (started elsewhere) can read neither from their own working directory, so they use the
    bytes the task carries."""
    shutil.copy(TIR, tmp_path / "car.toml")
    shutil.copytree(VEHICLES / "tyres", tmp_path / "tyres")
    monkeypatch.chdir(tmp_path)
    worker_dirs = set(cluster[1].run(os.getcwd).values())
    assert str(tmp_path) not in worker_dirs and not any((Path(d) / "tyres").exists() for d in worker_dirs)
    args = ("tire", "car.toml", "--sweep", "road.mu=0.6,0.9", "--slip-angles", "0:6:2", "-f", "csv")
    serial, dask_run = both(cluster[0], tmp_path, *args)
    assert serial == dask_run and serial[0] == 0 and len(serial[1].splitlines()) > 4


def _run_while_killing(cluster, args, kills: int):
    """The command on the cluster, while workers are killed (SIGKILL) as they run its tasks:
    the first one seen running one, then (``kills`` 2) the worker that runs one of the
    first's tasks again."""
    address, client = cluster
    client.wait_for_workers(2, timeout=60)  # (the nannies restart the workers killed before)
    pids = client.run(os.getpid)
    killed: list[str] = []
    done = threading.Event()

    def killer():
        lost: set = set()  # the tasks the killed worker had
        while not done.is_set() and len(killed) < kills:
            processing = client.processing()
            if not set(processing) <= set(pids):  # a worker restarted by its nanny
                pids.update(client.run(os.getpid))
            for worker, keys in processing.items():
                if worker in pids and worker not in killed and keys and (not killed or lost & set(keys)):
                    lost = set(keys)
                    os.kill(pids[worker], signal.SIGKILL)
                    killed.append(worker)
                    break
            time.sleep(0.005)

    thread = threading.Thread(target=killer)
    thread.start()
    try:
        out = cli(*args, "--scheduler", address)[:3]
    finally:
        done.set()
        thread.join()
    return out, killed


HANDLING = ("handling-diagram", SAAB, "--sweep", "mass.cg_height=0.40:0.50:0.02", "-f", "csv")


def test_a_worker_killed_mid_run_is_retried_and_the_table_is_complete(cluster):
    serial = cli(*HANDLING, "--jobs", "1")[:3]
    out, killed = _run_while_killing(cluster, HANDLING, kills=1)
    assert len(killed) == 1
    assert out == serial and serial[0] == 0


def test_a_task_lost_more_often_than_retried_fails_the_run_with_one_line(cluster):
    """allowed-failures 1: the second worker killed under the same work gives the task up."""
    out, killed = _run_while_killing(cluster, HANDLING, kills=2)
    assert len(killed) == 2
    code, stdout, stderr = out
    assert code == 2 and stdout == ""
    assert stderr.startswith("vdyn: --scheduler: ") and len(stderr.splitlines()) == 1, stderr


def test_a_scheduler_that_cannot_be_reached_is_one_line(tmp_path):
    import dask

    with dask.config.set({"distributed.comm.timeouts.connect": "0.5s"}):
        code, out, err, _ = cli("check", RWD, "--scheduler", "tcp://127.0.0.1:1")
    assert code == 2 and out == ""
    assert err.startswith('vdyn: --scheduler: cannot reach a Dask scheduler there (given "tcp://127.0.0.1:1"')
    assert len(err.splitlines()) == 1


def test_the_scheduler_comes_from_vdyn_scheduler_and_empty_is_none(cluster, monkeypatch, tmp_path):
    monkeypatch.setenv("VDYN_SCHEDULER", "tcp://127.0.0.1:1 and more")
    code, _, err, _ = cli("snapshot", RWD, "--commands", "traction")
    assert code == 2 and err.startswith('vdyn: --scheduler: not an address (given "tcp://127.0.0.1:1 and more"')
    monkeypatch.setenv("VDYN_SCHEDULER", cluster[0])
    on_cluster = cli("snapshot", RWD, "--commands", "traction")[:3]
    monkeypatch.setenv("VDYN_SCHEDULER", "")
    assert on_cluster == cli("snapshot", RWD, "--commands", "traction")[:3] and on_cluster[0] == 0


def test_a_scheduler_without_workers_is_one_line_after_the_connect_timeout():
    import dask

    with distributed.LocalCluster(n_workers=0, processes=False, dashboard_address=":0", scheduler_port=0) as empty:
        with dask.config.set({"distributed.comm.timeouts.connect": "0.5s"}):
            code, out, err, _ = cli("check", RWD, "--scheduler", empty.scheduler_address)
    assert code == 2 and out == "" and len(err.splitlines()) == 1
    assert err.startswith("vdyn: --scheduler: the scheduler has no workers (given ")


@pytest.mark.parametrize("weights", [[0.5] * 10_000, [150.0] * 40, [3.0] * 7 + [900.0] + [3.0] * 50])
@pytest.mark.parametrize("workers", [2, 64])
def test_tasks_are_chunks_of_work_that_keep_the_overhead_under_5_percent(weights, workers):
    """Every task but the last holds at least 20 x the per-task overhead of estimated work,
    the items in order, each once; about four tasks per worker where the work allows."""
    from vdyn.cluster import TASK_OVERHEAD_MS, chunks_for

    chunks = chunks_for(weights, workers)
    assert [i for chunk in chunks for i in chunk] == list(range(len(weights)))
    assert all(sum(weights[i] for i in chunk) >= 20 * TASK_OVERHEAD_MS for chunk in chunks[:-1])
    assert len(chunks) <= 4 * workers + 1
    closed = sum(weights[i] for chunk in chunks[:-1] for i in chunk)
    assert (len(chunks) - 1) * TASK_OVERHEAD_MS <= 0.05 * closed + 1e-9
