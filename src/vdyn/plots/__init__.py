"""What the calculators' figures (``--plot FILE``, ``Result.plot``) share; each figure is its
calculator's ``figure`` function. matplotlib is imported only here, when a plot is asked for."""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

from vdyn.errors import OptionError, given
from vdyn.result import Result


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend, or a clear error without the extra."""
    try:
        import matplotlib
    except ImportError:
        raise OptionError("plot", "needs matplotlib (install the plot extra: pip install 'vdyn[plot]')") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def panels(plt, ax, shape: tuple[int, int], **subplots):
    """The figure and its panels: new ones from ``plt.subplots(*shape, **subplots)``, laid out
    tight when drawn, or the caller's ``ax`` (:meth:`vdyn.result.Result.plot`): one Axes for a
    one-panel figure, else a sequence of as many Axes as the figure has panels."""
    n = shape[0] * shape[1]
    if ax is None:
        fig, axes = plt.subplots(*shape, **subplots)
        fig.set_layout_engine("tight")
        return fig, axes
    import numpy as np

    given_axes = list(np.ravel(np.array(ax, dtype=object)))
    if len(given_axes) != n:
        expected = "one Axes" if n == 1 else f"a sequence of {n} Axes"
        raise ValueError(f"this figure has {n} panel{'s' * (n > 1)}: ax must be {expected} (given {len(given_axes)})")
    return given_axes[0].figure, given_axes[0] if n == 1 else tuple(given_axes)


def column(result: Result, name: str, units: str) -> list:
    j = [c.name for c in result.columns].index(name)
    c = result.columns[j]
    return [c.display(row[j], units) for row in result.rows]


def summary_value(result: Result, name: str, units: str):
    for c, v in result.entries:
        if c.name == name:
            return c.display(v, units)
    return None


def mark_speed(axes, speed: float | None, text: str, color, linestyle: str, speeds) -> None:
    """A vertical line at ``speed`` on each of ``axes`` (within the plotted ``speeds``), labelled
    ``text SPEED`` at the foot of the last one; nothing where the speed is None."""
    if speed is None or speed > max(speeds):
        return
    for ax in axes:
        ax.axvline(speed, color=color, linestyle=linestyle, linewidth=1)
    axes[-1].annotate(
        f"{text} {speed:.0f}", (speed, 0), xytext=(3, 3), textcoords="offset points", color=color, fontsize=8
    )


def axis_label(result: Result, name: str, units: str) -> str:
    from vdyn.render import _label

    return _label(next(c for c in [*result.columns, *(c for c, _ in result.entries)] if c.name == name), units)


def write_plot(results: list[Result], path: str, units: str, figure: Callable[..., Any] | None) -> None:
    """Draw ``results`` with ``figure`` (the calculator's declared figure,
    :attr:`vdyn.calculators.base.Calculator.figure`) into ``path``."""
    ext = os.path.splitext(path)[1].lower()
    if ext not in (".png", ".svg"):
        raise OptionError("plot", f"unsupported file type (given {given(path)}, expected a .png or .svg file)")
    if figure is None:
        raise OptionError("plot", f"{results[0].command} has no figure")
    plt = pyplot()
    fig = figure(plt, results, units)
    try:
        fig.savefig(path, dpi=120)
    except OSError as exc:
        raise OptionError("plot", f"cannot write {given(path)}: {exc.strerror or exc}") from None
    finally:
        plt.close(fig)
    import sys

    from vdyn.errors import one_line

    try:
        sys.stderr.write(one_line(f"note: wrote {path}") + "\n")
    except (OSError, ValueError):
        pass  # stderr gone: the figure is written all the same


#: The figures' axis labels of quantities without a unit (a ratio, a coefficient): every
#: other axis label names its unit in brackets (tests/test_figures.py)
DIMENSIONLESS = frozenset(
    {
        "yaw rate / steady-state yaw rate",
        "$\\psi$ = side force / static axle load ($a_y/g$ in a steady turn)",
        "lateral acceleration $a_y/g$",
        "slip ratio $\\kappa$",
        "Bounce: relative motion",
        "Pitch: relative motion",
        "yaw moment coefficient $N/(W\\,L)$",
    }
)
