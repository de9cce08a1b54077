"""Starter specs for ``vdyn new``: commented, valid, and complete enough for every calculator."""

from __future__ import annotations

from importlib import resources

from vdyn.errors import OptionError

NAMES = ("sedan", "fwd-hatch", "rwd-sports")


def template_text(name: str) -> str:
    if name not in NAMES:
        raise OptionError("template", f"unknown template {name!r} (expected one of {', '.join(NAMES)})")
    return resources.files(__package__).joinpath(f"{name}.toml").read_text(encoding="utf-8")
