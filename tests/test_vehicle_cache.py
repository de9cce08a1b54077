"""The validated-vehicle cache (vdyn.vehicle.cache): a hit is the vehicle validation builds, and
anything that changes what validation would read gives a miss."""

from __future__ import annotations

import dataclasses
import io
import os
import pickle
import shutil
import sys

import numpy as np
import pytest

from conftest import ROOT, VEHICLES, cli
from vdyn.errors import InputError
from vdyn.spec import loader, source
from vdyn.vehicle import Vehicle, cache

SALOON = str(VEHICLES / "rrl-lr314-saloon.toml")


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """An empty cache of this test's own; ``validations`` counts the loader's validations."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv("VDYN_NO_CACHE", raising=False)
    calls: list[str] = []
    real = loader.load_bytes

    def counted(raw, source, overrides):
        calls.append(source)
        return real(raw, source, overrides)

    monkeypatch.setattr(loader, "load_bytes", counted)
    return calls


def entries() -> list[str]:
    folder = cache.cache_folder()
    return sorted(os.listdir(folder)) if os.path.isdir(folder) else []


def same(a, b) -> bool:
    """Field by field equality of two vehicles (arrays element by element, NaN equal to NaN)."""
    if dataclasses.is_dataclass(a):
        return type(a) is type(b) and all(same(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    if isinstance(a, (tuple, list)):
        return type(a) is type(b) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and np.array_equal(a, b, equal_nan=True)
    if isinstance(a, float):
        return isinstance(b, float) and (a == b or (a != a and b != b))
    return type(a) is type(b) and a == b


@pytest.mark.parametrize("path", sorted(VEHICLES.glob("*.toml")), ids=lambda p: p.stem)
def test_a_hit_is_the_vehicle_validation_builds(path, folder):
    fresh = Vehicle.from_spec(loader.load_spec(str(path)))
    folder.clear()
    first = cache.load_vehicle(str(path), [])
    second = cache.load_vehicle(str(path), [])
    assert folder == [str(path)]  # validated once, then taken from the cache
    assert same(first, fresh) and same(second, fresh)
    assert len(entries()) == 1


def test_every_command_prints_the_same_from_the_cache(folder, monkeypatch):
    """Each command on a bundled car: the uncached output, the run that fills the cache and
    the run served by it are identical (the envelope, slow, is left to the vehicle test above:
    the same vehicle gives the same answers)."""
    runs = [
        ("traction", "gillespie-rwd-sedan", ("csv", "json", "table")),
        ("brake-efficiency", "gillespie-brake-example", ("csv",)),
        ("understeer", "saab-9-3", ("csv",)),
        ("handling-diagram", "saab-9-3", ("json",)),
        ("tire", "rrl-lr314-saloon-tir", ("csv",)),
        ("acceleration", "bma4723-drivetrain-problem", ("csv",)),
        ("road-load", "gillespie-heavy-truck", ("csv",)),
        ("stopping", "rrl-lr314-saloon", ("json",)),
        ("ride", "vdyn-ride-example", ("csv",)),
        ("anti-squat", "vdyn-ride-example", ("csv",)),
        ("rollover", "gillespie-rwd-sedan", ("csv",)),
        ("transient", "tme102-problem3", ("csv",)),
    ]
    monkeypatch.chdir(ROOT)
    uncached = 0
    for command, car, formats in runs:
        args = [command, f"vehicles/{car}.toml"] + (["--decel", "0.5"] if command == "stopping" else [])
        for fmt in formats:
            monkeypatch.setenv("VDYN_NO_CACHE", "1")
            plain = cli(*args, "-f", fmt)[:3]
            uncached += 1
            monkeypatch.delenv("VDYN_NO_CACHE")
            filling, served = cli(*args, "-f", fmt)[:3], cli(*args, "-f", fmt)[:3]
            assert plain[0] == 0, plain[2]
            assert filling == plain and served == plain, (command, fmt)
    # every uncached run validated; with the cache on, each car only once
    assert len(folder) == uncached + len({car for _, car, _ in runs})


def test_a_changed_spec_is_validated_again(tmp_path, folder):
    spec = tmp_path / "car.toml"
    text = (VEHICLES / "rrl-lr314-saloon.toml").read_text()
    spec.write_text(text)
    before = cache.load_vehicle(str(spec), [])
    spec.write_text(text + "\n# edited\n")
    cache.load_vehicle(str(spec), [])
    assert len(folder) == 2  # a byte changed: a new key
    changed = text.replace('name = "', 'name = "changed ', 1)
    spec.write_text(changed)
    after = cache.load_vehicle(str(spec), [])
    assert after.name == "changed " + before.name and len(folder) == 3


def test_overrides_source_and_folder_are_part_of_the_key(tmp_path, folder, monkeypatch):
    base = cache.load_vehicle(SALOON, [])
    other = cache.load_vehicle(SALOON, ["road.mu=0.5"])
    assert other.road_mu == 0.5 and base.road_mu != 0.5
    assert cache.load_vehicle(SALOON, ["road.mu=0.5"]).road_mu == 0.5
    assert len(folder) == 2
    monkeypatch.chdir(tmp_path)  # a relative .tir path would resolve elsewhere
    cache.load_vehicle(SALOON, [])
    assert len(folder) == 3


def test_a_changed_tir_file_is_read_again(tmp_path, folder):
    spec = tmp_path / "car.toml"
    shutil.copy(VEHICLES / "rrl-lr314-saloon-tir.toml", spec)
    tir_name = "tyres/mf61-205-60r15.tir"
    assert f'tir = "{tir_name}"' in spec.read_text()
    (tmp_path / tir_name).parent.mkdir(parents=True, exist_ok=True)
    shutil.copy(VEHICLES / tir_name, tmp_path / tir_name)
    first = cache.load_vehicle(str(spec), [])
    cache.load_vehicle(str(spec), [])
    assert len(folder) == 1
    tir = tmp_path / tir_name
    text = tir.read_text(encoding="latin-1")
    line = next(ln for ln in text.splitlines() if ln.strip().upper().startswith("PDY1"))
    value = float(line.split("=")[1].split()[0])
    tir.write_text(text.replace(line, f"PDY1 = {value * 0.9!r}"), encoding="latin-1")
    second = cache.load_vehicle(str(spec), [])
    assert len(folder) == 2
    assert second.front.tire.tir["PDY1"] == pytest.approx(0.9 * first.front.tire.tir["PDY1"])


def test_changed_code_is_a_new_key(folder, monkeypatch):
    cache.load_vehicle(SALOON, [])
    monkeypatch.setattr(cache, "code_fingerprint", lambda: b"another version of the code")
    cache.load_vehicle(SALOON, [])
    assert len(folder) == 2


def test_the_fingerprint_covers_every_vdyn_module():
    lines = cache.code_fingerprint().decode().splitlines()
    for module in ("spec/models.py", "spec/rules.py", "spec/tir.py", "vehicle/__init__.py", "quantities.py"):
        assert any(f"/vdyn/{module}:" in line.replace(os.sep, "/") for line in lines), module
    assert any("/pydantic/" in line.replace(os.sep, "/") for line in lines)


def test_a_bad_spec_is_never_cached(tmp_path, folder):
    spec = tmp_path / "bad.toml"
    spec.write_text(
        (VEHICLES / "rrl-lr314-saloon.toml").read_text().replace('cg_height = "0.52 m"', 'cg_height = "-0.52 m"')
    )
    for _ in range(2):
        with pytest.raises(InputError) as exc:
            cache.load_vehicle(str(spec), [])
        assert "mass.cg_height" in "\n".join(exc.value.lines)
    assert entries() == [] and len(folder) == 2


def test_an_unreadable_entry_is_validated_again(folder):
    first = cache.load_vehicle(SALOON, [])
    (name,) = entries()
    for garbage in (b"", b"not a pickle", cache.FORMAT + b"\x80\x05truncated", cache.FORMAT + pickle.dumps([1, 2])):
        with open(os.path.join(cache.cache_folder(), name), "wb") as fh:
            fh.write(garbage)
        assert same(cache.load_vehicle(SALOON, []), first)
    assert len(folder) == 5


def test_off_or_unwritable_the_cache_changes_nothing(tmp_path, folder, monkeypatch):
    monkeypatch.setenv("VDYN_NO_CACHE", "1")
    cache.load_vehicle(SALOON, [])
    cache.load_vehicle(SALOON, [])
    assert entries() == [] and len(folder) == 2
    monkeypatch.delenv("VDYN_NO_CACHE")
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))  # a file where the folder would go
    assert cache.load_vehicle(SALOON, []).name
    assert len(folder) == 3


def test_stdin_specs_are_keyed_by_their_bytes(folder, monkeypatch):
    text = (VEHICLES / "gillespie-rwd-sedan.toml").read_text()
    names = []
    for body in (text, text.replace('name = "', 'name = "other ', 1), text):
        source.reset_stdin()
        monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(body.encode())))
        names.append(cache.load_vehicle("-", []).name)
    assert names[1] == "other " + names[0] and names[2] == names[0]
    assert len(folder) == 2


def test_old_entries_are_pruned(folder, monkeypatch):
    monkeypatch.setattr(cache, "MAX_ENTRIES", 5)
    for i in range(7):
        cache.load_vehicle(SALOON, [f"road.mu={0.5 + 0.01 * i}"])
    assert 3 <= len(entries()) <= 5


def test_a_removed_working_directory_only_turns_the_cache_off(tmp_path, folder, monkeypatch):
    gone = tmp_path / "gone"
    gone.mkdir()
    monkeypatch.chdir(gone)
    gone.rmdir()
    assert cache.load_vehicle(SALOON, []).name and len(folder) == 1
    assert cache.load_vehicle(SALOON, []).name and len(folder) == 2  # nothing stored
