"""Figure and axes arguments shared by :mod:`decoupling.plots` and
:mod:`decoupling.schematics` (matplotlib is imported only when called)."""
from __future__ import annotations

from collections.abc import Mapping

__all__ = ["fig_ax", "check_fig", "as_dict"]


def fig_ax(ax, figsize=None):
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes

    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    elif not isinstance(ax, Axes):
        raise TypeError(f"ax must be a matplotlib Axes or None, got "
                        f"{type(ax).__name__}")
    else:
        fig = ax.figure
    return fig, ax


def check_fig(fig):
    """``fig`` must be None or a matplotlib Figure (or SubFigure)."""
    from matplotlib.figure import FigureBase

    if fig is not None and not isinstance(fig, FigureBase):
        raise TypeError(f"fig must be a matplotlib Figure or None, got "
                        f"{type(fig).__name__}")
    return fig


def as_dict(d, name, *, empty=True):
    """``d`` must be a mapping (of curve names to data)."""
    if not isinstance(d, Mapping):
        raise TypeError(f"{name} must be a dict of name -> data, got "
                        f"{type(d).__name__}")
    if not empty and not d:
        raise ValueError(f"{name} must not be empty")
    return d
