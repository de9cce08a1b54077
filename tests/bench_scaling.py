"""The numbers of docs/scaling.md (not part of the tests): ``python tests/bench_scaling.py [N]``.

N envelope variants (a ``vdyn sample`` Latin hypercube over three spec values of the LR 314
saloon, ``combined-braking-envelope --decels 0:0.5:0.1`` at each) evaluated serially
(``--jobs 1``), with ``--jobs 2`` and on a two-worker LocalCluster (``--scheduler``); the
outputs compared byte for byte; wall time and the CPU time of every process involved (the
client, its workers, the cluster's scheduler, nannies and workers), and the CPU time of
``python -c "import numpy"`` measured in the same run. Then the per-task overhead of the
cluster: 400 one-item tasks of a function that does nothing, through
:func:`vdyn.cluster.run_task` as every vdyn task runs.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VDYN = str(Path(sys.executable).parent / "vdyn")
SALOON = str(ROOT / "vehicles" / "rrl-lr314-saloon.toml")


class Meter:
    """Wall time, and the CPU time of this process and of every process under it while the
    block runs (polled every 20 ms with psutil: the workers of ``--jobs`` are the fork
    server's children, which no ``getrusage`` of this process counts). Each process counts
    its own time only (every descendant is polled itself; adding its parent's
    ``children_*`` as well counted a reaped worker twice), and this process without the
    polling thread (the measurement's own cost)."""

    def __enter__(self) -> Meter:
        import psutil

        self._me = psutil.Process()
        self._poller = -1  # the polling thread's native id, once it runs
        self._seen: dict[int, tuple[float, float]] = {}  # pid -> (first, last) CPU s
        self._poll()
        self._first = {pid: first for pid, (first, _) in self._seen.items()}
        self._wall = time.perf_counter()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()
        return self

    def _poll(self) -> None:
        import psutil

        for p in [self._me, *self._me.children(recursive=True)]:
            try:
                if p.pid == self._me.pid:
                    used = sum(t.user_time + t.system_time for t in p.threads() if t.id != self._poller)
                else:
                    t = p.cpu_times()
                    used = t.user + t.system
            except psutil.Error:
                continue
            first = self._seen.get(p.pid, (used, used))[0]
            self._seen[p.pid] = (first, used)

    def _run(self) -> None:
        self._poller = threading.get_native_id()
        while not self._stop.wait(0.02):
            self._poll()

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()
        self._poll()
        self.wall = time.perf_counter() - self._wall
        self.cpu = sum(last - self._first.get(pid, 0.0) for pid, (_, last) in self._seen.items())


def timed(args: list[str], out: Path) -> tuple[float, float]:
    """(wall s, CPU s) of a command, its stdout to ``out``."""
    with Meter() as m, open(out, "wb") as fh:
        subprocess.run(args, stdout=fh, check=True, cwd=ROOT)
    return m.wall, m.cpu


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    work = Path(tempfile.mkdtemp(prefix="vdyn-scaling-"))
    numpy = min(timed([sys.executable, "-c", "import numpy"], work / "np")[1] for _ in range(3))
    table = work / "variants.csv"
    subprocess.run(
        [VDYN, "sample", SALOON, "--vary", "mass.cg_height=0.45:0.6", "--vary", "road.mu=0.6:1.0",
         "--vary", "geometry.wheelbase=2.4:2.8", "--n", str(n), "--seed", "1", "-o", str(table)],
        check=True,
    )  # fmt: skip
    run = [VDYN, "combined-braking-envelope", SALOON, "--sweep-file", str(table), "--decels", "0:0.5:0.1",
           "-f", "csv", "--max-seconds", "100000"]  # fmt: skip
    rows = {}
    rows["serial (--jobs 1)"] = timed([*run, "--jobs", "1"], work / "serial.csv")
    rows["--jobs 2"] = timed([*run, "--jobs", "2"], work / "jobs2.csv")

    import dask
    import distributed

    import vdyn.cluster

    with Meter() as whole:
        with dask.config.set({"distributed.worker.multiprocessing-method": "spawn"}):
            cluster = distributed.LocalCluster(
                n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0", scheduler_port=0
            )
        started = time.perf_counter() - whole._wall
        with open(work / "cluster.csv", "wb") as fh:
            subprocess.run([*run, "--scheduler", cluster.scheduler_address], stdout=fh, check=True, cwd=ROOT)
        ran = time.perf_counter() - whole._wall
        # the per-task overhead: one-item tasks of a function that does nothing, CPU of every process
        import operator

        client = distributed.Client(cluster, set_as_default=False)
        payload = (0, {}, [], vdyn.__version__)
        warm = [client.submit(vdyn.cluster.run_task, operator.add, payload, [1], pure=False) for _ in range(20)]
        client.gather(warm)
        tasks = 400
        with Meter() as overhead:
            futures = [
                client.submit(vdyn.cluster.run_task, operator.add, payload, [i], pure=False) for i in range(tasks)
            ]
            client.gather(futures)
        client.close()
        cluster.close()
    rows["LocalCluster, 2 workers (--scheduler)"] = (ran, whole.cpu)
    per_task = overhead.cpu / tasks

    digests = {name: hashlib.sha256((work / f).read_bytes()).hexdigest()[:12] for name, f in
               zip(rows, ("serial.csv", "jobs2.csv", "cluster.csv"), strict=True)}  # fmt: skip
    lines = (work / "serial.csv").read_bytes().count(b"\n")
    print(f"{n} variants x 6 decelerations ({lines - 1} rows); python -c 'import numpy': {numpy:.3f} s CPU")
    print(f"{'run':40} {'wall s':>8} {'CPU s':>8} {'CPU/numpy':>10}  sha256")
    for name, (w, c) in rows.items():
        print(f"{name:40} {w:8.1f} {c:8.1f} {c / numpy:10.0f}  {digests[name]}")
    print(
        f"LocalCluster start: {started:.1f} s wall (its CPU is in its row, with closing it and the overhead runs); "
        f"per-task overhead: {per_task * 1000:.2f} ms CPU (client, scheduler and worker), "
        f"{overhead.wall / tasks * 1000:.2f} ms wall"
    )
    print("identical" if len(set(digests.values())) == 1 else "DIFFERENT OUTPUTS")
    print(f"load average: {os.getloadavg()}")


if __name__ == "__main__":
    main()
