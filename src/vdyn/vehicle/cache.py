"""The validated-vehicle cache: the :class:`~vdyn.vehicle.Vehicle` of a spec seen before.

Validating a spec costs most of a one-off command's start-up: pydantic and the spec models
take ~0.15 s to import and build, more than the numpy import. A calculator run whose spec
(the same bytes, ``--set`` overrides and folder) was validated before takes the vehicle
built then from disk and never imports them, the way the unit-factor cache of
:mod:`vdyn.quantities` spares pint.

An entry is keyed by a SHA-256 of everything the validation read: the spec's bytes, the
overrides, the source as given and the working directory (``.tir`` paths resolve against
them), the Python, numpy and vdyn versions, and a fingerprint of the code that validates
(size and modification time of every module of the vdyn package and of the top-level
modules of pydantic and pydantic-core). It also records the size and modification time of
every file the spec names (``.tir`` files) and is used only while they are unchanged. Only a successful
validation is stored: a bad spec is validated, and reported, on every run.

Entries are pickles (written atomically, ``os.replace``) in ``$XDG_CACHE_HOME/vdyn/vehicles``
(``~/.cache`` without it), a folder only its user can read or write; beyond
:data:`MAX_ENTRIES` the oldest go. An entry that cannot be read or written is ignored (the
spec is then validated as usual); ``VDYN_NO_CACHE=1`` turns the cache off.
"""

from __future__ import annotations

import os
import sys
from functools import lru_cache
from typing import TYPE_CHECKING

from vdyn.spec.source import read_source

if TYPE_CHECKING:
    from vdyn.vehicle import Vehicle

#: Most entries kept; storing one more removes the oldest fifth.
MAX_ENTRIES = 500
FORMAT = b"vdyn-vehicle-cache 1"


def enabled() -> bool:
    return not os.environ.get("VDYN_NO_CACHE")


def cache_folder() -> str:
    """``$XDG_CACHE_HOME/vdyn/vehicles`` (``~/.cache/vdyn/vehicles`` without it)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "vdyn", "vehicles")


def _stamps(folder: str, files) -> list[bytes]:
    """``path:size:mtime`` of the modules among ``files`` of ``folder``."""
    out = []
    for f in sorted(files):
        if f.endswith((".py", ".so", ".toml")):
            st = os.stat(os.path.join(folder, f))
            out.append(f"{folder}/{f}:{st.st_size}:{st.st_mtime_ns}".encode())
    return out


@lru_cache(maxsize=1)
def code_fingerprint() -> bytes:
    """Size and modification time of every module of vdyn and of the top-level modules of
    pydantic and pydantic-core (a reinstall rewrites them), with the Python, numpy and vdyn
    versions: any change to the code that validates a spec or builds its vehicle gives new keys."""
    import importlib.util

    import numpy

    import vdyn

    parts = [FORMAT, sys.version.encode(), numpy.__version__.encode(), vdyn.__version__.encode()]
    for root, dirs, files in os.walk(os.path.dirname(os.path.abspath(vdyn.__file__))):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        parts += _stamps(root, files)
    for name in ("pydantic", "pydantic_core"):
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.origin:
            folder = os.path.dirname(spec.origin)
            parts += _stamps(folder, os.listdir(folder))
    return b"\n".join(parts)


def entry_key(raw: bytes, source: str, overrides: list[str]) -> str:
    """The key of a spec's entry (hex SHA-256), see the module docstring."""
    import hashlib
    import json

    h = hashlib.sha256(code_fingerprint())
    h.update(json.dumps([source, os.getcwd(), list(overrides)]).encode())
    h.update(b"\0")
    h.update(raw)
    return h.hexdigest()


def _file_stamps(vehicle: Vehicle) -> list[tuple[str, int, int]]:
    """(path, size, mtime) of every file the spec names and the vehicle was built from."""
    paths = {axle.tire.tir.path for axle in (vehicle.front, vehicle.rear) if axle.tire.tir is not None}
    out = []
    for path in sorted(paths):
        st = os.stat(path)
        out.append((path, st.st_size, st.st_mtime_ns))
    return out


def cached_vehicle(key: str) -> Vehicle | None:
    """The vehicle stored under ``key``, or None (no entry, unreadable, or a named file changed)."""
    if not enabled():
        return None
    import pickle

    try:
        with open(os.path.join(cache_folder(), key), "rb") as fh:
            if fh.read(len(FORMAT)) != FORMAT:
                return None
            entry = pickle.load(fh)  # noqa: S301 (the user's own cache folder, mode 0700)
        vehicle, stamps = entry["vehicle"], entry["files"]
        for path, size, mtime in stamps:
            st = os.stat(path)
            if (st.st_size, st.st_mtime_ns) != (size, mtime):
                return None
    except Exception:  # missing, truncated, from another version of a class: validate again
        return None
    from vdyn.vehicle import Vehicle

    return vehicle if isinstance(vehicle, Vehicle) else None


def store_vehicle(key: str, vehicle: Vehicle) -> None:
    """Keep ``vehicle`` under ``key`` (silently nothing where the folder is not writable)."""
    if not enabled():
        return
    import pickle
    import tempfile

    folder = cache_folder()
    try:
        data = FORMAT + pickle.dumps({"vehicle": vehicle, "files": _file_stamps(vehicle)}, protocol=5)
        os.makedirs(folder, mode=0o700, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, os.path.join(folder, key))
        _prune(folder)
    except (OSError, pickle.PicklingError, TypeError, AttributeError):
        pass


def _prune(folder: str) -> None:
    """Beyond :data:`MAX_ENTRIES`, remove the oldest fifth of the entries."""
    entries = [e for e in os.scandir(folder) if e.is_file() and not e.name.endswith(".tmp")]
    if len(entries) <= MAX_ENTRIES:
        return
    entries.sort(key=lambda e: e.stat().st_mtime_ns)
    for e in entries[: len(entries) - MAX_ENTRIES * 4 // 5]:
        try:
            os.remove(e.path)
        except OSError:
            pass


def load_vehicle(source: str, overrides: list[str]) -> Vehicle:
    """The vehicle of a spec with its ``--set`` overrides: from the cache where the same
    spec was validated before, else validated (:func:`vdyn.spec.loader.load_bytes`) and
    stored. Raises :class:`vdyn.errors.InputError` for a bad spec, as the loader does."""
    raw = read_source(source)
    try:
        key = entry_key(raw, source, overrides) if enabled() else ""
    except OSError:  # e.g. the working directory was removed: validate without the cache
        key = ""
    vehicle = cached_vehicle(key) if key else None
    if vehicle is None:
        from vdyn.spec.loader import load_bytes
        from vdyn.vehicle import Vehicle

        vehicle = Vehicle.from_spec(load_bytes(raw, source, overrides))
        if key:
            store_vehicle(key, vehicle)
    return vehicle
