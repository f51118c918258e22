"""Figures of ``occsim bench``'s scaling curves: measured points on log-log axes with the
fitted power law through them (the fits come from ``occsim.bench.scaling``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from occsim.reporting.figures import new_figure


def draw_scaling(path: Path, series: dict[str, tuple[list[float], list[float]]],
                 exponents: dict[str, tuple[float, float]], xlabel: str, ylabel: str, title: str) -> Path:
    """One line of points per series (label -> (x, y)) and, for each label in ``exponents``
    (label -> (slope, intercept) of log y on log x), the fitted ``y = e^intercept x^slope``
    dashed over the same x range, its slope in the legend. Writes a PNG to ``path``."""
    fig = new_figure(5.5, 3.8)
    ax = fig.add_subplot(1, 1, 1)
    for label, (x, y) in series.items():
        line, = ax.plot(x, y, marker="o", linestyle="-", label=label)
        if label in exponents:
            slope, intercept = exponents[label]
            xs = np.geomspace(min(x), max(x), 50)
            ax.plot(xs, np.exp(intercept) * xs ** slope, linestyle="--", color=line.get_color(),
                    label=f"{label}: fit, slope {slope:.2f}")
    from matplotlib.ticker import NullFormatter, ScalarFormatter

    ax.set_xscale("log")
    ax.set_yscale("log")
    # plain numbers at the measured x (a log axis would label 6 as 6 x 10^0)
    ax.set_xticks(sorted({float(v) for x, _ in series.values() for v in x}))
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(ScalarFormatter())
        axis.set_minor_formatter(NullFormatter())
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path


def draw_binned(path: Path, x: list[float], y: list[float], fit: tuple[float, float] | None, xlabel: str,
                ylabel: str, title: str) -> Path:
    """Points (x, y) on linear axes (a bin's mean x and its median y) and, with ``fit`` =
    (slope, intercept), that line dashed over the same x range, its slope in the legend."""
    fig = new_figure(5.5, 3.8)
    ax = fig.add_subplot(1, 1, 1)
    line, = ax.plot(x, y, marker="o", linestyle="-", label="median per bin")
    if fit is not None:
        xs = np.linspace(min(x), max(x), 20)
        ax.plot(xs, fit[1] + fit[0] * xs, linestyle="--", color=line.get_color(),
                label=f"least squares over every replan: {fit[0]:+.2f} per vehicle")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path
