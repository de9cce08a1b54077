"""Tyre force models behind one interface (:class:`~vdyn.physics.tires.base.Tire`), and the
one place that picks a model by its spec name (:func:`make_tire`).

Models (``[tires] model``): ``linear``, ``magic-formula``, ``dugoff``, ``table``, ``brush``,
``burckhardt``, and ``tir`` (a .tir Magic Formula file); combined slip for all of them in
:mod:`vdyn.physics.tires.combined` (the cornering solver) and :mod:`vdyn.physics.tires.slip`
(forces at a slip angle and ratio). A model's module is imported when a tyre of that model is
first made (start-up time: a command imports only the models of its spec's tyres).
"""

from __future__ import annotations

from importlib import import_module

from vdyn.physics.tires.base import Tire

#: The module and class of each model, by its spec name.
_CLASSES: dict[str, tuple[str, str]] = {
    "linear": ("linear", "LinearTire"),
    "magic-formula": ("magic_formula", "MagicFormulaTire"),
    "dugoff": ("dugoff", "DugoffTire"),
    "table": ("table", "TableTire"),
    "brush": ("brush", "BrushTire"),
    "burckhardt": ("burckhardt", "BurckhardtTire"),
    "tir": ("tir_tire", "TirTire"),
}


def model_class(model: str) -> type[Tire]:
    """The :class:`Tire` subclass of ``model`` (its spec name)."""
    module, name = _CLASSES[model]
    return getattr(import_module(f"vdyn.physics.tires.{module}"), name)


def make_tire(model: str = "linear", **parameters) -> Tire:
    """The tyre of ``model`` with ``parameters`` (the fields of its class, SI)."""
    return model_class(model)(**parameters)


def __getattr__(name: str):
    """``MODELS``: every model's class by its spec name (imports them all)."""
    if name == "MODELS":
        return {model: model_class(model) for model in _CLASSES}
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["MODELS", "Tire", "make_tire", "model_class"]
