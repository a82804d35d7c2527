"""Schematics drawn from code: control block diagrams and model drawings.

Two families of drawings, both returning a :class:`matplotlib.figure.Figure`
and accepting ``ax=None``, never calling ``plt.show()``:

* **Block diagrams** (:func:`block_diagram`, with the shortcuts
  :func:`chain_diagram` for a decoupled plant such as the report's Figs 1.5,
  1.7, 5.6, 5.7 and :func:`feedback_diagram` for a decentralised loop such as
  Figs 1.14, 1.15, 5.12, 5.13). Labels are strings that may hold matplotlib
  mathtext (``r"$J_\\tau^{-T}$"``).
* **Model drawings** of the gravimeter (:func:`gravimeter`, Figs 1.1, 1.20,
  1.22, 1.24), of one strut (:func:`strut`, Fig 1.2) and of a plant as a
  named-signal block (:func:`plant_block`, Fig 1.3). They are drawn from the
  model's own parameters (:func:`decoupling.plants.gravimeter_model`), so
  they change when the parameters change (``la=0.35``, ``ha=0``...).

Block-diagram data model
------------------------
``blocks`` is a sequence of dicts, one per element:

``name`` (str, unique), ``xy`` (centre, diagram units), ``label`` (str,
optional), ``kind`` (``"block"`` rectangle, default; ``"sum"`` summing
junction; ``"node"`` an invisible terminal for an external input or output;
``"branch"`` a take-off point drawn as a dot), ``size`` (``(w, h)`` of a
block, default ``(1.0, 0.7)``; radius of a sum, default 0.15).

``wires`` is a sequence of dicts, one arrow each: ``src`` and ``dst``
(block names or ``(x, y)`` points), ``label`` (text along the wire,
optional), ``via`` (list of ``(x, y)`` corner points for orthogonal
routing), ``sign`` (``"+"`` or ``"-"`` drawn at a summing junction's entry),
``label_at`` (index of the segment that carries the label, default: the
longest), ``label_side`` (``"above"``/``"below"``/``"left"``/``"right"``).

``groups`` is a sequence of dicts drawing a dashed frame around some blocks:
``members`` (names), ``label``, ``pad`` (default 0.25), ``label_loc``
(``"top"`` or ``"bottom"``).

A wire leaves and enters rectangles on the side facing its neighbouring
point; if that point lies level with (or straight above) the block, the wire
keeps its height (or abscissa), so several parallel wires can enter one tall
block (see :func:`plant_block`).
"""
from __future__ import annotations


import numpy as np

from ._figures import as_dict as _as_dict
from ._figures import fig_ax as _fig_ax
from .plots import LABELS as _LABELS
from ._validate import (as_array, as_bool, as_int, as_names, as_nonnegative,
                        as_positive, as_real)

__all__ = [
    "block_diagram",
    "chain_diagram",
    "feedback_diagram",
    "plant_block",
    "gravimeter",
    "strut",
    "test_model",
    "manipulator_2d",
    "manipulator_3d",
    "stewart_geometry",
]

_BLOCK_SIZE = (1.0, 0.7)
_SUM_RADIUS = 0.15
_KINDS = ("block", "sum", "node", "branch")


# ----------------------------------------------------------------------
# validation helpers
# ----------------------------------------------------------------------
def _point(p, name):
    try:
        arr = np.asarray(p, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a pair of numbers (x, y), got "
                        f"{type(p).__name__}") from None
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be a finite pair (x, y), got {p!r}")
    return arr


def _check_blocks(blocks):
    if isinstance(blocks, dict) or isinstance(blocks, str):
        raise TypeError("blocks must be a sequence of dicts, got "
                        f"{type(blocks).__name__}")
    out = {}
    for i, b in enumerate(blocks):
        if not isinstance(b, dict):
            raise TypeError(f"blocks[{i}] must be a dict, got {type(b).__name__}")
        unknown = sorted(set(b) - {"name", "xy", "label", "kind", "size",
                                   "fontsize", "style"})
        if unknown:
            raise ValueError(f"blocks[{i}] has unknown key(s) {unknown}")
        if "name" not in b or not isinstance(b["name"], str):
            raise ValueError(f"blocks[{i}] needs a 'name' (str)")
        name = b["name"]
        if name in out:
            raise ValueError(f"blocks: duplicate name {name!r}")
        kind = b.get("kind", "block")
        if kind not in _KINDS:
            raise ValueError(f"blocks[{i}] ({name!r}): kind must be one of "
                             f"{_KINDS}, got {kind!r}")
        xy = _point(b.get("xy"), f"blocks[{i}]['xy'] ({name!r})")
        if kind == "block":
            size = b.get("size", _BLOCK_SIZE)
            w, h = _point(size, f"blocks[{i}]['size'] ({name!r})")
            if w <= 0 or h <= 0:
                raise ValueError(f"blocks[{i}]['size'] ({name!r}) must be "
                                 f"positive, got {size!r}")
        elif kind == "sum":
            r = as_positive(b.get("size", _SUM_RADIUS),
                            f"blocks[{i}]['size'] ({name!r}), the radius of a sum,")
            w = h = 2 * r
        else:
            w = h = 0.0
        label = b.get("label", "")
        if not isinstance(label, str):
            raise TypeError(f"blocks[{i}]['label'] ({name!r}) must be a str")
        out[name] = {"xy": xy, "w": float(w), "h": float(h), "kind": kind,
                     "label": label, "fontsize": b.get("fontsize", 11),
                     "style": b.get("style", "solid")}
    return out


def _port(block, toward):
    """Point on the outline of ``block`` where a wire to ``toward`` attaches."""
    c, kind = block["xy"], block["kind"]
    if kind in ("node", "branch"):
        return c.copy()
    d = toward - c
    hw, hh = block["w"] / 2, block["h"] / 2
    if kind == "sum":
        if abs(d[0]) >= abs(d[1]):
            return c + np.array([np.sign(d[0]) * hw, 0.0])
        return c + np.array([0.0, np.sign(d[1]) * hh])
    # rectangle: keep the height / abscissa when level with the block
    if abs(d[0]) > hw and abs(d[1]) <= hh + 1e-12:
        return np.array([c[0] + np.sign(d[0]) * hw, toward[1]])
    if abs(d[1]) > hh and abs(d[0]) <= hw + 1e-12:
        return np.array([toward[0], c[1] + np.sign(d[1]) * hh])
    if abs(d[0]) / max(hw, 1e-12) >= abs(d[1]) / max(hh, 1e-12):
        return c + np.array([np.sign(d[0]) * hw, 0.0])
    return c + np.array([0.0, np.sign(d[1]) * hh])


def _draw_block(ax, b):
    from matplotlib.patches import Circle, FancyBboxPatch

    x, y = b["xy"]
    if b["kind"] == "block":
        ax.add_patch(FancyBboxPatch((x - b["w"] / 2, y - b["h"] / 2), b["w"], b["h"],
                                    boxstyle="square,pad=0", fc="white", ec="k",
                                    lw=1.2, ls=b["style"], zorder=3))
        ax.text(x, y, b["label"], ha="center", va="center",
                fontsize=b["fontsize"], zorder=4)
    elif b["kind"] == "sum":
        ax.add_patch(Circle((x, y), b["w"] / 2, fc="white", ec="k", lw=1.2,
                            zorder=3))
        if b["label"]:
            ax.text(x, y + b["h"] / 2 + 0.05, b["label"], ha="center",
                    va="bottom", fontsize=b["fontsize"] - 2)
    elif b["kind"] == "branch":
        ax.plot([x], [y], "o", color="k", ms=4, zorder=4)
        if b["label"]:
            ax.text(x, y + 0.08, b["label"], ha="center", va="bottom",
                    fontsize=b["fontsize"] - 1)
    elif b["label"]:                       # node: a terminal label
        ax.text(x, y, b["label"], ha="center", va="center",
                fontsize=b["fontsize"])


def _resolve(end, blocks, name):
    if isinstance(end, str):
        if end not in blocks:
            raise ValueError(f"{name} names an unknown block {end!r}; known: "
                             f"{sorted(blocks)}")
        return blocks[end]
    return {"xy": _point(end, name), "w": 0.0, "h": 0.0, "kind": "node",
            "label": ""}


def _draw_wire(ax, i, w, blocks):
    if not isinstance(w, dict):
        raise TypeError(f"wires[{i}] must be a dict, got {type(w).__name__}")
    unknown = sorted(set(w) - {"src", "dst", "label", "via", "sign",
                               "label_at", "label_side", "arrow", "fontsize"})
    if unknown:
        raise ValueError(f"wires[{i}] has unknown key(s) {unknown}")
    for key in ("src", "dst"):
        if key not in w:
            raise ValueError(f"wires[{i}] needs a {key!r}")
    src = _resolve(w["src"], blocks, f"wires[{i}]['src']")
    dst = _resolve(w["dst"], blocks, f"wires[{i}]['dst']")
    via = [_point(p, f"wires[{i}]['via'][{k}]") for k, p in
           enumerate(w.get("via", []))]
    first = via[0] if via else dst["xy"]
    last = via[-1] if via else src["xy"]
    p0 = _port(src, first)
    p1 = _port(dst, last)
    if not via and src["kind"] not in ("block",) and dst["kind"] == "block":
        p1 = _port(dst, p0)
    if not via and dst["kind"] not in ("block",) and src["kind"] == "block":
        p0 = _port(src, p1)
    pts = np.array([p0, *via, p1])
    ax.plot(pts[:-1, 0], pts[:-1, 1], color="k", lw=1.1, zorder=2,
            solid_capstyle="butt")
    if w.get("arrow", True):
        ax.annotate("", xy=pts[-1], xytext=pts[-2],
                    arrowprops=dict(arrowstyle="-|>", color="k", lw=1.1,
                                    shrinkA=0, shrinkB=0, mutation_scale=11),
                    zorder=2)
    else:
        ax.plot(pts[-2:, 0], pts[-2:, 1], color="k", lw=1.1, zorder=2)
    sign = w.get("sign")
    if sign is not None:
        if sign not in ("+", "-"):
            raise ValueError(f"wires[{i}]['sign'] must be '+' or '-', got {sign!r}")
        d = pts[-2] - pts[-1]
        n = d / (np.linalg.norm(d) or 1.0)
        perp = np.array([-n[1], n[0]])
        if perp[1] < 0 or (perp[1] == 0 and perp[0] < 0):
            perp = -perp
        at = pts[-1] + 0.16 * n + 0.12 * perp
        ax.text(*at, "$-$" if sign == "-" else "$+$", ha="center", va="center",
                fontsize=10, zorder=4)
    label = w.get("label")
    if label:
        seg = np.diff(pts, axis=0)
        lengths = np.linalg.norm(seg, axis=1)
        k = w.get("label_at")
        if k is None:
            k = int(np.argmax(lengths))
        k = as_int(k, f"wires[{i}]['label_at']")
        if not -len(seg) <= k < len(seg):
            raise ValueError(f"wires[{i}]['label_at'] must be a segment index "
                             f"in [0, {len(seg)}), got {k!r}")
        mid = (pts[k] + pts[k + 1]) / 2
        horizontal = abs(seg[k][0]) >= abs(seg[k][1])
        side = w.get("label_side", "above" if horizontal else "right")
        offsets = {"above": ((0, 0.07), "center", "bottom"),
                   "below": ((0, -0.07), "center", "top"),
                   "left": ((-0.07, 0), "right", "center"),
                   "right": ((0.07, 0), "left", "center")}
        if side not in offsets:
            raise ValueError(f"wires[{i}]['label_side'] must be one of "
                             f"{sorted(offsets)}, got {side!r}")
        off, ha, va = offsets[side]
        ax.text(mid[0] + off[0], mid[1] + off[1], label, ha=ha, va=va,
                fontsize=w.get("fontsize", 10), zorder=4)
    return pts


def _draw_group(ax, i, g, blocks):
    from matplotlib.patches import Rectangle

    if not isinstance(g, dict):
        raise TypeError(f"groups[{i}] must be a dict, got {type(g).__name__}")
    members = g.get("members")
    if not members or isinstance(members, str):
        raise ValueError(f"groups[{i}]['members'] must be a non-empty list of "
                         "block names")
    for m in members:
        if m not in blocks:
            raise ValueError(f"groups[{i}] names an unknown block {m!r}")
    pad = as_nonnegative(g.get("pad", 0.25), f"groups[{i}]['pad']")
    lo = np.min([blocks[m]["xy"] - [blocks[m]["w"] / 2, blocks[m]["h"] / 2]
                 for m in members], axis=0) - pad
    hi = np.max([blocks[m]["xy"] + [blocks[m]["w"] / 2, blocks[m]["h"] / 2]
                 for m in members], axis=0) + pad
    ax.add_patch(Rectangle(lo, *(hi - lo), fill=False, ec="k", lw=1.0,
                           ls=(0, (5, 3)), zorder=1))
    label = g.get("label", "")
    loc = g.get("label_loc", "top")
    if loc not in ("top", "bottom"):
        raise ValueError(f"groups[{i}]['label_loc'] must be 'top' or 'bottom'")
    if label:
        y = hi[1] + 0.06 if loc == "top" else lo[1] - 0.06
        ax.text((lo[0] + hi[0]) / 2, y, label, ha="center",
                va="bottom" if loc == "top" else "top", fontsize=11)
    return lo, hi


def block_diagram(blocks, wires, *, groups=(), ax=None, title=None,
                  margin=0.35, scale=1.0):
    """Draw a control block diagram.

    Parameters
    ----------
    blocks : sequence of dict
        The elements (see the module notes): ``name``, ``xy``, and optionally
        ``label``, ``kind`` (``"block"``, ``"sum"``, ``"node"``,
        ``"branch"``), ``size``, ``fontsize``, ``style`` (line style of a
        block's outline).
    wires : sequence of dict
        The arrows: ``src``, ``dst`` and optionally ``label``, ``via``,
        ``sign``, ``label_at``, ``label_side``, ``arrow`` (False: a plain
        line, to join a branch).
    groups : sequence of dict, optional
        Dashed frames around ``members`` with a ``label`` (e.g. the
        decoupled plant :math:`G_x`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure if None; its size follows the diagram).
    title : str, optional
    margin : float
        Blank border around the drawing [diagram units].
    scale : float
        Inches per diagram unit for a new figure.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``blocks``, ``wires`` or ``groups`` are not sequences of dicts,
        a label is not a string, ``margin`` or ``scale`` is not a real
        number, or ``ax`` is not an Axes.
    ValueError
        On an unknown key, a duplicate or unknown block name, a bad kind,
        a non-finite position or a non-positive size, ``margin < 0`` or
        ``scale <= 0``.

    Examples
    --------
    >>> fig = block_diagram(
    ...     [{"name": "in", "xy": (0, 0), "kind": "node"},
    ...      {"name": "G", "xy": (1.5, 0), "label": "$G$"},
    ...      {"name": "out", "xy": (3, 0), "kind": "node"}],
    ...     [{"src": "in", "dst": "G", "label": r"$\\tau$"},
    ...      {"src": "G", "dst": "out", "label": "$a$"}])
    """
    B = _check_blocks(blocks)
    if isinstance(wires, (dict, str)):
        raise TypeError(f"wires must be a sequence of dicts, got "
                        f"{type(wires).__name__}")
    if isinstance(groups, (dict, str)):
        raise TypeError(f"groups must be a sequence of dicts, got "
                        f"{type(groups).__name__}")
    scale = as_positive(scale, "scale")
    margin = as_nonnegative(margin, "margin")
    pts = [b["xy"] + s * np.array([b["w"], b["h"]]) / 2
           for b in B.values() for s in (-1, 1)]
    fig, ax = _fig_ax(ax)
    for b in B.values():
        _draw_block(ax, b)
    for i, w in enumerate(wires):
        pts.extend(_draw_wire(ax, i, w, B))
    for i, g in enumerate(groups):
        lo, hi = _draw_group(ax, i, g, B)
        pts.extend([lo - [0, 0.3], hi + [0, 0.3]])
    pts = np.array(pts)
    lo = pts.min(axis=0) - margin
    hi = pts.max(axis=0) + margin
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.axis("off")
    if title:
        ax.set_title(title)
    if len(fig.axes) == 1:
        size = (hi - lo) * scale
        fig.set_size_inches(max(size[0], 2.0), max(size[1], 1.0))
    return fig


def _check_labels(labels, name):
    if isinstance(labels, str) or not all(isinstance(s, str) for s in labels):
        raise TypeError(f"{name} must be a sequence of str")
    labels = list(labels)
    if not labels:
        raise ValueError(f"{name} must not be empty")
    return labels


def _chain_group(group, group_label, n):
    """The ``groups`` argument of :func:`block_diagram` framing blocks
    ``b<i>`` of a chain of ``n`` (``group``: indices, True for all, None)."""
    if group is None:
        return ()
    idx = list(range(n)) if group is True else list(group)
    for i in idx:
        if not 0 <= as_int(i, "group indices") < n:
            raise ValueError(f"group indices must be in [0, {n}), got {i!r}")
    return [{"members": [f"b{i}" for i in idx], "label": group_label or ""}]


def chain_diagram(labels, signals, *, group=None, group_label=None, ax=None,
                  spacing=2.0, size=_BLOCK_SIZE, title=None):
    """A chain of blocks in series, optionally framed as one new plant.

    Draws ``signals[0] -> [labels[0]] -> signals[1] -> ... -> signals[-1]``,
    e.g. the report's Fig 1.5 (``J_tau^{-T} -> G -> J_a^{-1}``, framed as
    :math:`G_x`) or Fig 1.7 (``V^{-H} -> G -> U^{-1}``, framed as
    :math:`G_{SVD}`).

    Parameters
    ----------
    labels : sequence of str, length n
        Block labels, left to right.
    signals : sequence of str, length n + 1
        Wire labels: the input, the n - 1 intermediate signals, the output.
    group : sequence of int or True, optional
        Indices of the blocks to frame with a dashed line (``True``: all).
    group_label : str, optional
        Label of the frame (e.g. ``r"$\\mathbf{G}_x$"``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure if None).
    spacing : float
        Distance between block centres [diagram units], > 0.
    size : (float, float)
        Block size (width, height) [diagram units].
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If labels are not strings.
    ValueError
        If ``len(signals) != len(labels) + 1`` or a group index is out of
        range.
    """
    labels = _check_labels(labels, "labels")
    signals = _check_labels(signals, "signals")
    n = len(labels)
    if len(signals) != n + 1:
        raise ValueError(f"signals must have len(labels) + 1 = {n + 1} entries, "
                         f"got {len(signals)}")
    spacing = as_positive(spacing, "spacing")
    blocks = [{"name": "in", "xy": (0.0, 0.0), "kind": "node"}]
    blocks += [{"name": f"b{i}", "xy": (spacing * (i + 1), 0.0),
                "label": lab, "size": size} for i, lab in enumerate(labels)]
    blocks += [{"name": "out", "xy": (spacing * (n + 1), 0.0), "kind": "node"}]
    names = ["in"] + [f"b{i}" for i in range(n)] + ["out"]
    wires = [{"src": a, "dst": b, "label": s}
             for a, b, s in zip(names[:-1], names[1:], signals)]
    return block_diagram(blocks, wires, groups=_chain_group(group, group_label, n),
                         ax=ax, title=title)


def feedback_diagram(labels, signals, *, controller=0, reference=None,
                     disturbance=None, group=None, group_label=None, ax=None,
                     spacing=1.9, size=_BLOCK_SIZE, title=None):
    """A negative-feedback loop around a chain of blocks.

    The chain ``labels`` (controller first, e.g. ``[K_c, J_tau^{-T}, G,
    J_a^{-1}]`` for the report's Fig 1.14, or ``[K_svd, V^{-H}, G, U^{-1}]``
    for Fig 1.15) sits in the forward path; its output is fed back to a
    summing junction in front of the controller (``u = -K y``).

    Parameters
    ----------
    labels : sequence of str, length n
        Blocks of the forward path, left to right.
    signals : sequence of str, length n
        Labels of the wires *after* each block (the last one is the fed-back
        output).
    controller : int
        Index of the block after the summing junction (default 0).
    reference : str, optional
        Label of an external input entering the summing junction; without
        it, the junction only changes the sign of the feedback.
    disturbance : str, optional
        Label of an exogenous input drawn from above into the block labelled
        ``G`` (or the middle block), e.g. the ground motion.
    group : sequence of int or True, optional
        Blocks to frame with a dashed line (e.g. the controller and the two
        decoupling matrices, the full controller implemented on the
        actuators).
    group_label : str, optional
        Label of the frame.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure if None).
    spacing : float
        Distance between block centres [diagram units], > 0.
    size : (float, float)
        Block size (width, height) [diagram units].
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError, ValueError
        As :func:`chain_diagram`; ``len(signals)`` must equal
        ``len(labels)``, and ``controller`` must be an integer index of a
        block (``ValueError`` otherwise).
    """
    labels = _check_labels(labels, "labels")
    signals = _check_labels(signals, "signals")
    n = len(labels)
    if len(signals) != n:
        raise ValueError(f"signals must have len(labels) = {n} entries, got "
                         f"{len(signals)}")
    if not 0 <= as_int(controller, "controller") < n:
        raise ValueError(f"controller must be an index in [0, {n}), got "
                         f"{controller!r}")
    spacing = as_positive(spacing, "spacing")
    h = float(size[1])
    x0 = 0.9 if reference else 0.0
    blocks = [{"name": "sum", "xy": (x0, 0.0), "kind": "sum"}]
    if reference:
        blocks.append({"name": "ref", "xy": (-0.2, 0.0), "kind": "node"})
    xs = [x0 + spacing * (i + 0.8) for i in range(n)]
    blocks += [{"name": f"b{i}", "xy": (x, 0.0), "label": lab, "size": size}
               for i, (x, lab) in enumerate(zip(xs, labels))]
    xout = xs[-1] + spacing * 0.9
    blocks += [{"name": "branch", "xy": (xout - 0.35 * spacing, 0.0),
                "kind": "branch"},
               {"name": "out", "xy": (xout, 0.0), "kind": "node"}]
    wires = []
    if reference:
        wires.append({"src": "ref", "dst": "sum", "label": reference,
                      "sign": "+"})
    wires.append({"src": "sum", "dst": "b0",
                  "label": r"$\epsilon$" if reference else ""})
    for i in range(n - 1):
        wires.append({"src": f"b{i}", "dst": f"b{i + 1}", "label": signals[i]})
    wires.append({"src": f"b{n - 1}", "dst": "branch", "label": signals[-1],
                  "arrow": False})
    wires.append({"src": "branch", "dst": "out"})
    ybot = -h / 2 - 0.7
    wires.append({"src": "branch", "dst": "sum",
                  "via": [(blocks[-2]["xy"][0], ybot), (x0, ybot)],
                  "sign": "-"})
    if disturbance:
        gi = next((i for i, lab in enumerate(labels) if lab.strip("$") in
                   ("G", r"\mathbf{G}", r"\boldsymbol{G}")), n // 2)
        blocks.append({"name": "dist", "xy": (xs[gi], h / 2 + 0.75),
                       "kind": "node"})
        wires.append({"src": "dist", "dst": f"b{gi}", "label": disturbance,
                      "label_side": "right"})
    return block_diagram(blocks, wires, groups=_chain_group(group, group_label, n),
                         ax=ax, title=title)


def plant_block(inputs, outputs, *, label="$G$", ax=None, width=1.4,
                pitch=0.4, wire=1.1, input_title=None, output_title=None):
    """A plant as one block with its named inputs and outputs (Fig 1.3).

    Parameters
    ----------
    inputs, outputs : sequence of str
        Signal names, drawn top to bottom (e.g. a plant's ``input_labels``).
        Names that are not mathtext are wrapped in ``$...$`` with a subscript
        for a trailing index (``"Ax1"`` -> ``$A_{x1}$``).
    label : str
        Label inside the block.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (a new figure if None).
    width, pitch, wire : float
        Block width, distance between wires, wire length [diagram units].
    input_title, output_title : str, optional
        A brace label for the input and output groups (e.g. "actuators").

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError, ValueError
        If the names are not non-empty sequences of str.
    """
    inputs = _check_labels(inputs, "inputs")
    outputs = _check_labels(outputs, "outputs")
    n = max(len(inputs), len(outputs))
    h = pitch * (n + 0.5)
    blocks = [{"name": "G", "xy": (0.0, 0.0), "label": label,
               "size": (width, h), "fontsize": 14}]
    wires = []
    for side, names, sgn in (("in", inputs, -1), ("out", outputs, 1)):
        ys = pitch * ((len(names) - 1) / 2 - np.arange(len(names)))
        for k, (nm, y) in enumerate(zip(names, ys)):
            node = f"{side}{k}"
            blocks.append({"name": node, "xy": (sgn * (width / 2 + wire), y),
                           "kind": "node"})
            lab = _mathname(nm)
            wires.append({"src": node, "dst": "G", "label": lab} if sgn < 0 else
                         {"src": "G", "dst": node, "label": lab})
    fig = block_diagram(blocks, wires, ax=ax)
    a = fig.axes[0] if ax is None else ax
    for title, x in ((input_title, -(width / 2 + wire / 2)),
                     (output_title, width / 2 + wire / 2)):
        if title:
            a.text(x, h / 2 + 0.15, title, ha="center", va="bottom", fontsize=9,
                   style="italic")
    if input_title or output_title:
        y0, y1 = a.get_ylim()
        a.set_ylim(y0, y1 + 0.3)
    return fig


def _mathname(name):
    if "$" in name:
        return name
    import re

    m = re.fullmatch(r"([A-Za-z])([A-Za-z]*)(\d*)", name)
    if not m:
        return name
    head, letters, digits = m.groups()
    sub = letters + digits
    return f"${head}_{{{sub}}}$" if sub else f"${head}$"


# ----------------------------------------------------------------------
# gravimeter drawings
# ----------------------------------------------------------------------
def _zigzag(p0, p1, n=6, width=0.04, lead=0.2):
    """Points of a spring symbol from p0 to p1 (any direction)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = p1 - p0
    L = np.linalg.norm(d)
    t = d / L
    nrm = np.array([-t[1], t[0]])
    a, b = lead * L, (1 - lead) * L
    s = np.linspace(a, b, 2 * n + 1)
    off = np.zeros_like(s)
    off[1:-1:2] = width
    off[2:-1:2] = -width
    pts = [p0, p0 + a * t]
    pts += [p0 + si * t + oi * nrm for si, oi in zip(s, off)]
    pts += [p0 + b * t, p1]
    return np.array(pts)


def _damper(ax, p0, p1, width=0.035, color="k", lw=1.0):
    """Dashpot symbol from p0 to p1."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = p1 - p0
    L = np.linalg.norm(d)
    t, nrm = d / L, np.array([-d[1], d[0]]) / L
    c0, c1 = p0 + 0.35 * L * t, p0 + 0.65 * L * t
    cup = [c1 + width * nrm, c0 + width * nrm, c0 - width * nrm, c1 - width * nrm]
    ax.plot(*np.array(cup).T, color=color, lw=lw)
    ax.plot(*np.array([p0, c0]).T, color=color, lw=lw)
    piston = p0 + 0.55 * L * t
    ax.plot(*np.array([piston + 0.8 * width * nrm, piston - 0.8 * width * nrm]).T,
            color=color, lw=lw * 1.6)
    ax.plot(*np.array([piston, p1]).T, color=color, lw=lw)


def _actuator(ax, p0, p1, width=0.03, color="C3", lw=1.0, label=None,
              fontsize=8):
    """Force actuator symbol (a box with an arrow) from p0 to p1."""
    from matplotlib.patches import Polygon

    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = p1 - p0
    L = np.linalg.norm(d)
    t, nrm = d / L, np.array([-d[1], d[0]]) / L
    c0, c1 = p0 + 0.3 * L * t, p0 + 0.7 * L * t
    box = [c0 + width * nrm, c1 + width * nrm, c1 - width * nrm, c0 - width * nrm]
    ax.add_patch(Polygon(box, closed=True, fc="white", ec=color, lw=lw, zorder=3))
    ax.plot(*np.array([p0, c0]).T, color=color, lw=lw)
    ax.plot(*np.array([c1, p1]).T, color=color, lw=lw)
    ax.annotate("", xy=c1 - 0.05 * L * t, xytext=c0 + 0.05 * L * t,
                arrowprops=dict(arrowstyle="-|>", color=color, lw=lw,
                                shrinkA=0, shrinkB=0, mutation_scale=7),
                zorder=4)
    if label:
        mid = (c0 + c1) / 2 + 1.6 * width * nrm
        ax.text(*mid, label, color=color, fontsize=fontsize, ha="center",
                va="center", zorder=5)


def _strut_symbol(ax, p_ground, p_body, *, scale=1.0, label=None,
                  annotate=False, fontsize=8, k=None, c=None, side=0):
    """Spring, damper and actuator in parallel between two end plates.

    ``side`` (-1, 0 or 1) shifts the three elements by one element spacing
    to one side of the strut's axis (the joints stay on it), so that the
    symbols of two struts that share a corner do not overlap.
    """
    pg, pb = np.asarray(p_ground, float), np.asarray(p_body, float)
    d = pb - pg
    L = np.linalg.norm(d)
    t, nrm = d / L, np.array([-d[1], d[0]]) / L
    gap = 0.09 * scale
    e0, e1 = pg + 0.12 * L * t, pb - 0.12 * L * t
    # end plates (spanning the shifted elements and the axis) and the stems
    for e, p in ((e0, pg), (e1, pb)):
        ax.plot(*np.array([e + (side + 1.25) * gap * nrm,
                           e + (side - 1.25) * gap * nrm]).T, color="k", lw=1.4)
        ax.plot(*np.array([p, e]).T, color="k", lw=1.2)
    e0, e1 = e0 + side * gap * nrm, e1 + side * gap * nrm
    # spring (+nrm), damper (centre), actuator (-nrm)
    spring = _zigzag(e0 + gap * nrm, e1 + gap * nrm, n=4, width=0.025 * scale,
                     lead=0.15)
    ax.plot(*spring.T, color="k", lw=0.9)
    _damper(ax, e0, e1, width=0.022 * scale, lw=0.9)
    _actuator(ax, e0 - gap * nrm, e1 - gap * nrm, width=0.02 * scale, lw=0.9)
    ax.plot(*np.array([pg]).T, "o", ms=3.5, mfc="white", mec="k", zorder=5)
    ax.plot(*np.array([pb]).T, "o", ms=3.5, mfc="white", mec="k", zorder=5)
    if annotate:
        # labels outside the strut, with leader lines: the spring's on its
        # side, the actuator's and the damper's on the other side
        mid = (e0 + e1) / 2
        for text, anchor, out, dy, color in (
                (k or "$k$", mid + gap * nrm, nrm, 0.0, "k"),
                (label or "$F$", mid - gap * nrm, -nrm, 0.15 * L, "C3"),
                (c or "$c$", mid, -nrm, -0.15 * L, "k")):
            at = mid + 3.0 * gap * out + dy * t
            ha = "center" if abs(out[0]) < 1e-9 else ("left" if out[0] > 0 else "right")
            ax.annotate(text, xy=anchor, xytext=at, fontsize=fontsize,
                        color=color, va="center", ha=ha,
                        arrowprops=dict(arrowstyle="-", color="0.5", lw=0.6,
                                        shrinkA=2, shrinkB=0))
    elif label:
        ax.text(*((e0 + e1) / 2 - 2.6 * gap * nrm), label, fontsize=fontsize,
                ha="center", va="center", color="C3")


def _ground(ax, p, normal, length=0.35, color="k"):
    """Hatched ground line through p, hatches on the side opposite normal."""
    p, n = np.asarray(p, float), np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    t = np.array([-n[1], n[0]])
    a, b = p - length / 2 * t, p + length / 2 * t
    ax.plot(*np.array([a, b]).T, color=color, lw=1.5)
    for s in np.linspace(0, 1, 8):
        q = a + s * (b - a)
        ax.plot(*np.array([q, q - 0.05 * n - 0.04 * t]).T, color=color, lw=0.7)


def _frame(ax, origin, name, *, size=0.22, color="C0", rz=True, fontsize=10,
           name_offset=(0.04, 0.04)):
    """Draw a planar frame: x and y arrows and an Rz (counter-clockwise) arc."""
    from matplotlib.patches import Arc

    o = np.asarray(origin, float)
    for d, lab in (((1, 0), "x"), ((0, 1), "y")):
        ax.annotate("", xy=o + size * np.array(d), xytext=o,
                    arrowprops=dict(arrowstyle="-|>", color=color, lw=1.4,
                                    shrinkA=0, shrinkB=0, mutation_scale=10),
                    zorder=6)
        ax.text(*(o + (size + 0.05) * np.array(d)), f"${lab}$", color=color,
                fontsize=fontsize - 1, ha="center", va="center", zorder=6)
    if rz:
        # the arc runs counter-clockwise from 15 to 290 deg; the head sits at
        # its 290 deg end and points along the counter-clockwise tangent
        r = 0.45 * size
        ax.add_patch(Arc(o, 2 * r, 2 * r, theta1=15, theta2=290, color=color,
                         lw=1.0, zorder=6))
        end = o + r * np.array([np.cos(np.radians(290)), np.sin(np.radians(290))])
        tang = np.array([-np.sin(np.radians(290)), np.cos(np.radians(290))])
        ax.annotate("", xy=end + 0.05 * tang, xytext=end,
                    arrowprops=dict(arrowstyle="-|>", color=color, lw=1.0,
                                    shrinkA=0, shrinkB=0, mutation_scale=8),
                    zorder=6)
        ax.text(*(o + np.array([-1.25 * r, -1.15 * r])), "$R_z$", color=color,
                fontsize=fontsize - 2, ha="right", va="top", zorder=6)
    ax.plot(*o, "o", color=color, ms=3.5, zorder=7)
    ax.text(*(o + np.array([-0.05, 0.05])), name, color=color,
            fontsize=fontsize, ha="right", va="bottom", zorder=7)


def _dim(ax, p0, p1, text, *, offset=(0, 0), fontsize=8, color="0.35"):
    """Dimension arrow between two points with a label at its middle."""
    p0 = np.asarray(p0, float) + offset
    p1 = np.asarray(p1, float) + offset
    ax.annotate("", xy=p1, xytext=p0,
                arrowprops=dict(arrowstyle="<|-|>", color=color, lw=0.7,
                                shrinkA=0, shrinkB=0, mutation_scale=6))
    mid = (p0 + p1) / 2
    horiz = abs(p1[0] - p0[0]) >= abs(p1[1] - p0[1])
    ax.text(mid[0] + (0 if horiz else 0.03), mid[1] + (0.03 if horiz else 0),
            text, ha="center" if horiz else "left",
            va="bottom" if horiz else "center", fontsize=fontsize, color=color)


def gravimeter(*, frames=None, ax=None, annotate=True, sensors=True,
               strut_labels=None, **overrides):
    """The gravimeter drawn from its model (report's Figs 1.1, 1.20-1.24).

    The body ``l x h`` centred on its centre of mass, the three struts
    (spring, damper and actuator in parallel) at their real joint points
    ``(-l/2, -ha)``, ``(-la, -h/2)``, ``(la, -h/2)`` and with their real
    length ``deq``, the two 2-axis accelerometers at ``(-l/2, -h/2)`` and
    ``(0, h/2)``, and frames. All positions come from
    :func:`decoupling.plants.gravimeter_model`.

    Parameters
    ----------
    frames : dict of str -> (float, float), optional
        Frames to draw, name (mathtext) to origin [m] in the centre-of-mass
        coordinates; default ``{"$\\{M\\}$": (0, 0)}`` (the centre of mass).
        Frames at the same origin are drawn once, with both names.
    ax : matplotlib.axes.Axes, optional
    annotate : bool
        Add the dimensions (``l, h, la, ha``) and the signal names.
    sensors : bool
        Draw the accelerometers.
    strut_labels : list of 3 str, optional
        Labels of the struts' actuators (mathtext), default
        ``$F_1$, $F_2$, $F_3$``; e.g. ``$\\tau_1$, ...`` for the report's
        section 2.
    **overrides : float
        Gravimeter parameters (``la=0.35``, ``ha=0``...), see
        :func:`decoupling.plants.gravimeter_parameters`.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        For an unknown or non-numeric parameter, ``frames`` that is not a
        dict, a non-numeric frame origin, ``annotate`` or ``sensors`` not a
        bool, ``strut_labels`` not a list of strings, or ``ax`` that is not
        an Axes.
    ValueError
        For a bad parameter value (see
        :func:`decoupling.plants.gravimeter_parameters`), a frame origin
        that is not a finite pair [m], or ``strut_labels`` without 3
        entries.
    """
    from matplotlib.patches import Rectangle

    from . import plants

    p = plants.gravimeter_parameters(**overrides)
    model = plants.gravimeter_model(**overrides)
    l, h, la, ha, deq = p["l"], p["h"], p["la"], p["ha"], p["deq"]
    if frames is None:
        frames = {r"$\{M\}$": (0.0, 0.0)}
    if not isinstance(frames, dict):
        raise TypeError(f"frames must be a dict name -> (x, y), got "
                        f"{type(frames).__name__}")
    frames = {str(k): _point(v, f"frames[{k!r}]") for k, v in frames.items()}
    annotate = as_bool(annotate, "annotate")
    sensors = as_bool(sensors, "sensors")
    strut_labels = as_names(strut_labels, 3, "strut_labels") or \
        [f"$F_{i + 1}$" for i in range(3)]
    fig, ax = _fig_ax(ax, figsize=(4.2 + 2.2 * l, 4.2 + 2.2 * h))
    ax.add_patch(Rectangle((-l / 2, -h / 2), l, h, fc="0.92", ec="k", lw=1.5,
                           zorder=1))
    # struts from the model: body point b_i, direction s_i, ground end b - deq s
    sc = min(l, h)
    for i, (b, s) in enumerate(zip(model.actuator_points, model.actuator_dirs)):
        g = b - deq * s
        # the elements of a strut are drawn on the side of its axis that
        # faces the centre of the body: struts meeting at a corner (la = l/2,
        # ha = h/2) then do not overlap
        nrm = np.array([-s[1], s[0]])
        toward = -float(np.dot(b, nrm))
        side = 0 if abs(toward) < 1e-9 else int(np.sign(toward))
        _strut_symbol(ax, g, b, scale=1.0, label=strut_labels[i] if annotate else None,
                      side=side)
        _ground(ax, g, s, length=0.3)
    if sensors:
        # the accelerometers sit on the body: their box is drawn inside it,
        # one corner at the measurement point
        for j, q in enumerate(model.sensor_points):
            inward = -np.sign(q) * (np.abs(q) > 1e-12)
            box = q + np.where(inward > 0, 0.0, np.where(inward < 0, -0.1, -0.05))
            ax.add_patch(Rectangle(box, 0.1, 0.1, fc="C2", ec="k", lw=0.8,
                                   zorder=5))
            ax.plot(*q, "o", color="k", ms=2.5, zorder=6)
            if annotate:
                for d, ax_name in (((1, 0), "x"), ((0, 1), "y")):
                    tip = q + 0.22 * np.array(d)
                    ax.annotate("", xy=tip, xytext=q, arrowprops=dict(
                        arrowstyle="-|>", color="C2", lw=1.0, shrinkA=0,
                        shrinkB=0, mutation_scale=8), zorder=6)
                    ax.text(*(tip + 0.07 * np.array(d)),
                            f"$a_{{{j + 1}{ax_name}}}$", color="C2", fontsize=8,
                            ha="center", va="center", zorder=6)
    # frames, merged when they share an origin
    merged = []
    for name, o in frames.items():
        for m in merged:
            if np.allclose(m[1], o, atol=1e-9):
                m[0].append(name)
                break
        else:
            merged.append(([name], o))
    for k, (names, o) in enumerate(merged):
        _frame(ax, o, ", ".join(names), color=f"C{k}" if k != 2 else "C4",
               size=0.22 * sc / 1.0)
    if annotate:
        _dim(ax, (-l / 2, -h / 2), (l / 2, -h / 2), "$l$",
             offset=(0, -deq - 0.17))
        _dim(ax, (l / 2, -h / 2), (l / 2, h / 2), "$h$", offset=(0.12, 0))
        if la != 0:
            _dim(ax, (0, -h / 2), (la, -h / 2), "$l_a$", offset=(0, 0.12))
        if ha != 0:
            _dim(ax, (-l / 2, 0), (-l / 2, -ha), "$h_a$", offset=(0.12, 0))
        ax.plot([0, 0], [-h / 2, h / 2], color="0.6", lw=0.5, ls=":", zorder=0)
        ax.plot([-l / 2, l / 2], [0, 0], color="0.6", lw=0.5, ls=":", zorder=0)
    pad = deq + 0.3
    ax.set_xlim(-l / 2 - pad, l / 2 + 0.3)
    ax.set_ylim(-h / 2 - pad, h / 2 + 0.4)
    ax.set_aspect("equal")
    ax.axis("off")
    return fig


def strut(*, ax=None, **overrides):
    """One strut: spring ``k``, damper ``c`` and force actuator in parallel.

    The report's Fig 1.2, labelled with the model's values.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
    **overrides : float
        Gravimeter parameters (``k``, ``c``, ``deq``...).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        For an unknown or non-numeric parameter, or ``ax`` that is not an
        Axes.
    ValueError
        For a bad parameter value (see
        :func:`decoupling.plants.gravimeter_parameters`).
    """
    from . import plants

    p = plants.gravimeter_parameters(**overrides)
    fig, ax = _fig_ax(ax, figsize=(5.0, 3.2))
    L = 1.0
    _strut_symbol(ax, (0.0, 0.0), (0.0, L), scale=2.6, annotate=True,
                  fontsize=9, k=f"$k$ = {p['k']:.6g} N/m",
                  c=f"$c$ = {p['c']:.4g} N/(m/s)", label=r"$F_i$")
    _ground(ax, (0.0, 0.0), (0.0, 1.0), length=0.7)
    ax.plot([-0.35, 0.35], [L, L], color="0.4", lw=4, solid_capstyle="butt")
    ax.text(0.0, L + 0.06, "body", ha="center", va="bottom", fontsize=8)
    ax.text(0.0, -0.09, "ground", ha="center", va="top", fontsize=8)
    ax.text(0.0, -0.2, f"rest length $d_{{eq}}$ = {p['deq']:.3g} m",
            fontsize=7, color="0.35", ha="center", va="top")
    ax.set_xlim(-1.6, 1.6)
    ax.set_ylim(-0.38, L + 0.25)
    ax.set_aspect("equal")
    ax.axis("off")
    return fig


def test_model(*, spurious=False, ax=None, annotate=True, **overrides):
    """The later version's test model drawn from its parameters.

    The body ``l x h`` centred on its centre of mass {M}, the three struts
    (spring, damper and force actuator in parallel, each measuring its own
    elongation) at their joint points ``b_i`` along their directions
    ``s_i``, and, with ``spurious=True``, the spurious mass on its spring
    and damper at ``spurious_point``, moving along ``spurious_dir``. All
    positions come from the parameters of
    :func:`decoupling.plants.test_model`; the struts' length is not a
    parameter of the model (the drawing uses ``0.45 min(l, h)``).

    Parameters
    ----------
    spurious : bool
        Draw the spurious mass.
    ax : matplotlib.axes.Axes, optional
    annotate : bool
        Add the dimensions (``l, h, la, ha``), the joint and signal names
        and the values of ``m, I, k, c`` (and ``mr, fr`` with
        ``spurious``).
    **overrides
        Test model parameters (``la=0.3``, ``b=...``, ``mr=10``...), see
        :data:`decoupling.plants.TEST_MODEL_PARAMETERS`.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        For an unknown or non-numeric parameter, ``spurious`` or
        ``annotate`` not a bool, or ``ax`` that is not an Axes.
    ValueError
        For a bad parameter value (see :func:`decoupling.plants.test_model`).
    """
    from matplotlib.patches import Rectangle

    from . import plants

    spurious = as_bool(spurious, "spurious")
    annotate = as_bool(annotate, "annotate")
    plants.test_model(spurious=spurious, **overrides)     # checks everything
    p = dict(plants.TEST_MODEL_PARAMETERS, **overrides)
    l, h, la, ha = (float(p[k]) for k in ("l", "h", "la", "ha"))
    if p["b"] is None:
        b = np.array([[-l / 2, -ha], [-la, -h / 2], [la, -h / 2]])
    else:
        b = np.array(p["b"], dtype=float)
    s = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])
    L = 0.5 * min(l, h)
    fig, ax = _fig_ax(ax, figsize=(2.6 + 1.6 * l, 1.2 + 1.6 * h))
    ax.add_patch(Rectangle((-l / 2, -h / 2), l, h, fc="0.92", ec="k", lw=1.5,
                           zorder=1))
    pts = [b, b - L * s]
    mids = b - L * s / 2
    for i, (bi, si) in enumerate(zip(b, s)):
        g = bi - L * si
        _strut_symbol(ax, g, bi, scale=L / 0.5)
        _ground(ax, g, si, length=0.6 * L)
        if annotate:
            # signal names beside the strut, on the side away from the others
            nrm = np.array([-si[1], si[0]])
            others = np.delete(mids, i, axis=0).mean(axis=0)
            if nrm @ (mids[i] - others) < 0:
                nrm = -nrm
            at = mids[i] + 0.42 * L * nrm
            ha_txt = "center" if abs(nrm[0]) < 0.5 else ("left" if nrm[0] > 0 else "right")
            ax.text(*at, rf"$\tau_{i + 1}$, $\mathcal{{L}}_{i + 1}$", fontsize=8,
                    color="C3", ha=ha_txt, va="center", zorder=6)
            pts.append(at + 0.5 * L * nrm)
    if annotate:
        # joint names, "b_1 = b_2" where joints coincide
        done = set()
        for i, bi in enumerate(b):
            if i in done:
                continue
            same = [j for j in range(len(b)) if np.allclose(b[j], bi, atol=1e-9)]
            done.update(same)
            name = " = ".join(f"b_{j + 1}" for j in same)
            ax.text(*(bi + 0.08 * L * np.array([1.0, 1.0])), f"${name}$",
                    fontsize=8, color="C0", ha="left", va="bottom", zorder=6)
    if spurious:
        mr, fr = float(p["mr"]), float(p["fr"])
        q = np.array([0.0, h / 2]) if p["spurious_point"] is None else \
            np.array(p["spurious_point"], dtype=float)
        e = np.array(p["spurious_dir"], dtype=float)
        e = e / np.linalg.norm(e)
        nrm = np.array([-e[1], e[0]])
        if nrm @ q < 0:                     # the post points out of the body
            nrm = -nrm
        post = q + 0.4 * L * nrm
        size = 0.4 * L
        centre = post + 1.3 * L * e
        ax.plot(*np.array([q, post]).T, color="C4", lw=1.2, zorder=4)
        ax.plot(*np.array([post - 0.12 * L * nrm, post + 0.12 * L * nrm]).T,
                color="C4", lw=1.4, zorder=4)
        ax.plot(*_zigzag(post + 0.08 * L * nrm, centre - size / 2 * e
                         + 0.08 * L * nrm, n=4, width=0.04 * L).T,
                color="C4", lw=0.9, zorder=4)
        _damper(ax, post - 0.08 * L * nrm, centre - size / 2 * e
                - 0.08 * L * nrm, width=0.035 * L, color="C4", lw=0.9)
        corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * size / 2
        box = centre + corners[:, :1] * e + corners[:, 1:] * nrm
        from matplotlib.patches import Polygon
        ax.add_patch(Polygon(box, closed=True, fc="C4", ec="k", alpha=0.6,
                             lw=0.8, zorder=5))
        ax.plot(*q, "o", color="C4", ms=3, zorder=6)
        pts.append(box)
        if annotate:
            ax.text(*(centre + 0.75 * size * nrm),
                    f"$m_r$ = {mr:.3g} kg\n$f_r$ = {fr:.3g} Hz",
                    fontsize=7, color="C4", ha="center", va="bottom", zorder=6)
            pts.append(centre + 2.2 * size * nrm)
    _frame(ax, (0.0, 0.0), r"$\{M\}$", size=0.22 * min(l, h) / 0.5 * 0.5)
    if annotate:
        d = 0.12 * min(l, h)
        _dim(ax, (-l / 2, h / 2), (l / 2, h / 2), "$l$", offset=(0, -2 * d))
        _dim(ax, (l / 2, -h / 2), (l / 2, h / 2), "$h$", offset=(d, 0))
        if la != 0:
            _dim(ax, (0, -h / 2), (la, -h / 2), "$l_a$", offset=(0, d))
        if ha != 0:
            _dim(ax, (-l / 2, 0), (-l / 2, -ha), "$h_a$", offset=(d, 0))
        ax.plot([0, 0], [-h / 2, h / 2], color="0.6", lw=0.5, ls=":", zorder=0)
        ax.plot([-l / 2, l / 2], [0, 0], color="0.6", lw=0.5, ls=":", zorder=0)
        ax.text(0.0, 0.25 * h, f"$m$ = {float(p['m']):.4g} kg\n"
                f"$I$ = {float(p['I']):.4g} kg m$^2$\n"
                f"$k_i$ = {_fmt_values(p['k'])} N/m\n"
                f"$c_i$ = {_fmt_values(p['c'])} N/(m/s)",
                fontsize=7, ha="center", va="center", color="0.25", zorder=6)
    allp = np.vstack([np.atleast_2d(x) for x in pts] +
                     [[[-l / 2, -h / 2], [l / 2, h / 2]]])
    pad = 0.25 * min(l, h)
    ax.set_xlim(allp[:, 0].min() - pad, allp[:, 0].max() + pad)
    ax.set_ylim(allp[:, 1].min() - pad, allp[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.axis("off")
    return fig


def _fmt_values(v):
    """One value (``15e3`` -> ``1.5e+04``) or the per-strut list."""
    arr = np.atleast_1d(np.asarray(v, dtype=float))
    if np.all(arr == arr[0]):
        return f"{arr[0]:.4g}"
    return ", ".join(f"{x:.4g}" for x in arr)


# ----------------------------------------------------------------------
# Manipulators: joints, struts and frames (chapters 3 to 5)
# ----------------------------------------------------------------------
def _as_view(view):
    """``(elevation, azimuth)`` [deg], two finite real numbers."""
    if isinstance(view, (str, bytes)) or not hasattr(view, "__len__") \
            or len(view) != 2:
        raise TypeError(f"view must be a pair (elevation, azimuth) in deg, "
                        f"got {view!r}")
    return as_real(view[0], "view"), as_real(view[1], "view")


def _frames_arg(frames, d):
    """Normalise ``frames`` to a list of (label, origin (d,), axes (d, d))."""
    out = []
    for label, val in _as_dict(frames or {}, "frames").items():
        if isinstance(val, tuple) and len(val) == 2:
            o, R = val
            R = as_array(R, f"frames[{label!r}] rotation", shape=(d, d))
        else:
            o, R = val, np.eye(d)
        o = as_array(o, f"frames[{label!r}]", shape=(d,))
        out.append((label, o, R))
    return out


def _struts_arg(b, s, a, d_allowed):
    b = as_array(b, "b", ndim=2)
    if b.shape[1] not in d_allowed:
        raise ValueError(f"b must have shape (n, {' or '.join(map(str, d_allowed))}), "
                         f"got {b.shape}")
    if s is not None:
        s = as_array(s, "s", shape=b.shape)
        norms = np.linalg.norm(s, axis=1)
        if np.any(norms == 0):
            raise ValueError("s has a zero-length direction")
        s = s / norms[:, None]
    if a is not None:
        a = as_array(a, "a", shape=b.shape)
    return b, s, a


def _extent(*arrays):
    pts = np.vstack([np.atleast_2d(x) for x in arrays if x is not None])
    span = float(np.max(np.ptp(pts, axis=0))) if len(pts) > 1 else 1.0
    return pts, span if span > 0 else 1.0


def _hull(points):
    """Convex hull of planar points, counter-clockwise (monotone chain)."""
    pts = sorted(set(map(tuple, np.round(np.asarray(points, float), 12))))
    if len(pts) < 3:
        return np.array(pts)

    def half(seq):
        out = []
        for q in seq:
            while len(out) >= 2:
                (x1, y1), (x2, y2) = np.subtract(out[-1], out[-2]), np.subtract(q, out[-2])
                if x1 * y2 - y1 * x2 > 0:
                    break
                out.pop()
            out.append(q)
        return out[:-1]

    return np.array(half(pts) + half(pts[::-1]))


def _spring_actuator(ax, p_ground, p_body, *, color="k", k_label=None,
                     tau_label=None, fontsize=9):
    """A spring and a force actuator in parallel between two end plates
    (the report's strut of Figs 3.1-3.3), sized by its own length."""
    pg, pb = np.asarray(p_ground, float), np.asarray(p_body, float)
    d = pb - pg
    L = np.linalg.norm(d)
    t, nrm = d / L, np.array([-d[1], d[0]]) / L
    if nrm[1] < -1e-9 or (abs(nrm[1]) <= 1e-9 and nrm[0] > 0):
        nrm = -nrm                  # the spring (and its label) above / left
    gap = 0.17 * L
    e0, e1 = pg + 0.1 * L * t, pb - 0.1 * L * t
    for e, p in ((e0, pg), (e1, pb)):
        ax.plot(*np.array([e + 1.3 * gap * nrm, e - 1.3 * gap * nrm]).T,
                color=color, lw=1.3)
        ax.plot(*np.array([p, e]).T, color=color, lw=1.1)
    spring = _zigzag(e0 + gap * nrm, e1 + gap * nrm, n=4, width=0.055 * L,
                     lead=0.15)
    ax.plot(*spring.T, color=color, lw=0.9)
    _actuator(ax, e0 - gap * nrm, e1 - gap * nrm, width=0.05 * L,
              color=color, lw=0.9)
    mid = (e0 + e1) / 2
    for text, side in ((k_label, 1.0), (tau_label, -1.0)):
        if text:
            out = side * nrm
            q = mid + side * 1.7 * gap * nrm
            ha = "center" if abs(out[0]) < 0.5 else ("left" if out[0] > 0 else "right")
            va = "center" if abs(out[1]) < 0.5 else ("bottom" if out[1] > 0 else "top")
            ax.text(*q, text, color=color, fontsize=fontsize, ha=ha, va=va,
                    zorder=5)


def manipulator_2d(b, s=None, *, a=None, frames=None, k=None, length=None,
                   lines=False, labels=True, ax=None, title=None,
                   body=None, struts=None, names=False):
    """Planar manipulator: joints, struts, lines of action and frames.

    Parameters
    ----------
    b : array_like, shape (n, 2)
        Body-side joint points [m].
    s : array_like, shape (n, 2), optional
        Strut directions [-], drawn as arrows of ``length`` from ``b``.
    a : array_like, shape (n, 2), optional
        Ground-side joint points [m]; the strut is drawn as a segment
        ``a -> b`` (with or without ``s``).
    frames : dict of str -> origin (2,) or (origin, rotation (2, 2)), optional
        Frames to draw as axis pairs, e.g. ``{"{M}": [0, 0], "{K}": O_K}``;
        the labels go next to the origins.
    k : array_like, shape (n,), optional
        Strut stiffnesses [N/m], written next to the joints.
    length : float, optional
        Arrow and frame-axis length [m] (default: a fifth of the drawing).
    lines : bool
        Also draw each strut's line of action (dashed), whose distances to
        an origin give the lever arms ``b x s``.
    labels : bool
        Number the struts (1-based).
    ax : matplotlib.axes.Axes, optional
    title : str, optional
    body : array_like, shape (m, 2), optional
        Points of the moving body [m], e.g. its joints and its centre of
        mass; their convex hull is drawn, filled, behind the struts.
    struts : float, optional
        Draw each strut as a spring and a force actuator in parallel, of
        this length [m], from a grounded end ``b_i - struts * s_i`` to the
        joint ``b_i`` (needs ``s``), as the report draws its planar
        manipulators (Figs 3.1-3.3).
    names : bool
        Label in the report's notation: joints ``b_i``, directions
        ``s_i`` (hatted) and, with ``struts``, the springs ``k_i`` and the
        actuators ``tau_i``, in place of the strut numbers (``k`` values,
        if given, are still written).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        On arrays of the wrong shape or non-finite values, a zero-length
        direction in ``s``, a ``length`` or ``struts`` that is not
        positive, or ``struts`` without ``s``.
    TypeError
        If an array is not real and numeric, ``frames`` is not a dict,
        ``length`` or ``struts`` is not a real number, ``lines``,
        ``labels`` or ``names`` is not a bool, or ``ax`` is not an Axes.
    """
    b, s, a = _struts_arg(b, s, a, (2,))
    fr = _frames_arg(frames, 2)
    n = b.shape[0]
    if k is not None:
        k = as_array(k, "k", shape=(n,))
    lines = as_bool(lines, "lines")
    labels = as_bool(labels, "labels")
    names = as_bool(names, "names")
    if body is not None:
        body = as_array(body, "body", ndim=2, shape=(None, 2))
    ground = None
    if struts is not None:
        if s is None:
            raise ValueError("struts needs the strut directions s")
        ground = b - as_positive(struts, "struts") * s
    pts, span = _extent(b, a, body, ground, *[o for _, o, _ in fr])
    L = 0.2 * span if length is None else as_positive(length, "length")
    fig, ax = _fig_ax(ax, figsize=(5.5, 4.5))
    if body is not None and len(body) >= 3:
        from matplotlib.patches import Polygon

        ax.add_patch(Polygon(_hull(body), closed=True, fc="0.9", ec="0.25",
                             lw=1.2, zorder=0))
    for i in range(n):
        c = f"C{i % 10}"
        if ground is not None:
            ki = f"{k[i]:g}" if k is not None else None
            _spring_actuator(
                ax, ground[i], b[i], color="0.2", fontsize=9 if names else 8,
                k_label=(f"$k_{{{i + 1}}}$" + (f" = {ki}" if ki else "")) if names
                else (f"k={ki}" if ki else None),
                tau_label=fr"$\tau_{{{i + 1}}}$" if names else None)
            _ground(ax, ground[i], s[i], length=0.5 * np.linalg.norm(b[i] - ground[i]))
        if a is not None:
            ax.plot(*np.c_[a[i], b[i]], color=c, lw=2.5, alpha=0.6)
            ax.plot(*a[i], "s", color=c, ms=5)
        if s is not None:
            ax.annotate("", xy=b[i] + L * s[i], xytext=b[i],
                        arrowprops=dict(arrowstyle="-|>", color=c, lw=1.5))
            if names:
                ax.annotate(f"$\\hat{{s}}_{{{i + 1}}}$", b[i] + L * s[i],
                            xytext=(4, 4), textcoords="offset points",
                            fontsize=10, color=c)
            if lines:
                t = np.array([-3.0, 3.0]) * span
                ax.plot(b[i, 0] + t * s[i, 0], b[i, 1] + t * s[i, 1], ls=":",
                        color=c, lw=0.9)
        ax.plot(*b[i], "o", color=c, ms=6, label=f"$b_{{{i + 1}}}$" if labels else None)
        if labels or names or k is not None:
            txt = (f"$b_{{{i + 1}}}$" if names else f"{i + 1}" if labels else "") + \
                  (f" (k={k[i]:g})" if k is not None and ground is None else "")
            if ground is None:
                off, ha, va = (5, -11), "left", "baseline"
            else:               # beside the joint, away from its strut
                u = np.array([s[i, 0] + s[i, 1], s[i, 1] - s[i, 0]]) / np.sqrt(2)
                off = tuple(8 * u)
                ha = "left" if u[0] > 1e-9 else "right"
                va = "bottom" if u[1] > 1e-9 else "top"
            ax.annotate(txt, b[i], xytext=off, textcoords="offset points",
                        fontsize=10 if names else 8, color=c, ha=ha, va=va)
    for j, (label, o, R) in enumerate(fr):
        c = "k" if j == 0 else ("C3" if j == 1 else f"C{(j + 4) % 10}")
        for axis in range(2):
            ax.annotate("", xy=o + 0.8 * L * R[:, axis], xytext=o,
                        arrowprops=dict(arrowstyle="->", color=c, lw=1.4))
        ax.plot(*o, "o", color=c, ms=4, mfc="white")
        ax.annotate(label, o, xytext=(-14, -13), textcoords="offset points",
                    color=c, fontsize=9)
    lo, hi = pts.min(0) - 0.35 * span, pts.max(0) + 0.35 * span
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel(_LABELS["x"])
    ax.set_ylabel(_LABELS["y"])
    if title:
        ax.set_title(title)
    return fig


def _screen_axes(view):
    """Unit vectors of the screen's right and up in data space for a 3-D
    view (elevation, azimuth) [deg] on a cube-aspect box."""
    e, a = np.radians(view[0]), np.radians(view[1])
    right = np.array([-np.sin(a), np.cos(a), 0.0])
    up = np.array([-np.sin(e) * np.cos(a), -np.sin(e) * np.sin(a), np.cos(e)])
    return right, up


def _groups(points, tol):
    """Indices of points grouped where they coincide (within ``tol``)."""
    groups = []
    for i, p in enumerate(points):
        for g in groups:
            if np.linalg.norm(points[g[0]] - p) <= tol:
                g.append(i)
                break
        else:
            groups.append([i])
    return groups


def _spread(y, gap):
    """Move the values ``y`` apart to at least ``gap``, keeping their order
    and, for each cluster, its mean."""
    order = np.argsort(y, kind="stable")
    out = np.asarray(y, float).copy()
    clusters = [[order[0]]] if len(order) else []
    for j in order[1:]:
        clusters[-1].append(j) if out[j] - out[clusters[-1][-1]] < gap \
            else clusters.append([j])
    changed = True
    while changed:
        changed = False
        for c in clusters:
            m = np.mean([y[j] for j in c])
            base = m - gap * (len(c) - 1) / 2
            for r, j in enumerate(c):
                out[j] = base + r * gap
        for c0, c1 in zip(clusters[:-1], clusters[1:]):
            if out[c1[0]] - out[c0[-1]] < gap - 1e-12:
                c0.extend(c1)
                clusters.remove(c1)
                changed = True
                break
    return out


def manipulator_3d(b, s=None, *, a=None, frames=None, points=None,
                   length=None, labels=True, ax=None, title=None,
                   view=(22, -60), names=False):
    """Spatial manipulator: joints, struts (segments or arrows) and frames.

    Parameters
    ----------
    b : array_like, shape (n, 3)
        Body-side joint points [m].
    s : array_like, shape (n, 3), optional
        Strut directions [-], drawn as arrows of ``length`` from ``b``.
    a : array_like, shape (n, 3), optional
        Ground-side joint points [m]; struts drawn as segments ``a -> b``
        (e.g. the legs of a Stewart platform).
    frames : dict of str -> origin (3,) or (origin, rotation (3, 3)), optional
        Frames drawn as labelled x (red), y (green), z (blue) triads.
    points : dict of str -> array_like (m, 3), optional
        Other labelled points [m] (e.g. spring attachment points).
    length : float, optional
        Arrow and triad length [m] (default: a fifth of the drawing).
    labels : bool
        Number the struts (1-based).
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        A 3-D axes (``projection="3d"``).
    title : str, optional
    view : (float, float)
        Elevation and azimuth [deg].
    names : bool
        Label the joints in the report's notation, ``b_i`` (and ``a_i``
        with ``a``), in place of the strut numbers.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Joints that coincide get one label (``"2, 7, 9"``); joint labels sit
    beside their joint, away from the centre of the drawing on the screen,
    and frame labels to the left of their origin, moved apart where
    origins are close, with a leader line to the origin.

    Raises
    ------
    ValueError
        On arrays of the wrong shape or non-finite values, a zero-length
        direction in ``s``, a ``length`` that is not positive, a ``view``
        that is not finite, or an ``ax`` that is not a 3-D axes.
    TypeError
        If an array is not real and numeric, ``frames`` or ``points`` is
        not a dict, ``length`` is not a real number, ``labels`` or
        ``names`` is not a bool, or ``view`` is not a pair of real numbers.
    """
    import matplotlib.pyplot as plt

    b, s, a = _struts_arg(b, s, a, (3,))
    fr = _frames_arg(frames, 3)
    pts_extra = {lab: as_array(p, f"points[{lab!r}]", ndim=2, shape=(None, 3))
                 for lab, p in _as_dict(points or {}, "points").items()}
    n = b.shape[0]
    labels = as_bool(labels, "labels")
    names = as_bool(names, "names")
    view = _as_view(view)
    if ax is None:
        fig = plt.figure(figsize=(6, 5))
        ax = fig.add_subplot(projection="3d")
    else:
        if getattr(ax, "name", "") != "3d":
            raise ValueError("ax must be a 3-D axes (projection='3d')")
        fig = ax.figure
    pts, span = _extent(b, a, *[o for _, o, _ in fr], *pts_extra.values())
    L = 0.2 * span if length is None else as_positive(length, "length")
    for i in range(n):
        c = f"C{i % 10}"
        if a is not None:
            ax.plot(*np.c_[a[i], b[i]], color=c, lw=2.2, alpha=0.75)
            ax.scatter(*a[i], color=c, marker="s", s=14)
        if s is not None:
            ax.quiver(*b[i], *(L * s[i]), color=c, lw=1.4,
                      arrow_length_ratio=0.25)
        ax.scatter(*b[i], color=c, s=20, depthshade=False)
    right, up = _screen_axes(view)
    centre = 0.5 * (pts.min(0) + pts.max(0))
    joint_sets = [(b, "b")] + ([(a, "a")] if a is not None and names else [])
    for P, letter in joint_sets if (labels or names) else []:
        for g in _groups(P, 1e-9 * span):
            v = P[g[0]] - centre
            u = (v @ right) * right + (v @ up) * up
            u = u / np.linalg.norm(u) if np.linalg.norm(u) > 1e-9 * span else up
            if names:
                txt = f"${letter}_{{{','.join(str(i + 1) for i in g)}}}$"
            else:
                txt = ", ".join(str(i + 1) for i in g)
            h = u @ right
            ax.text(*(P[g[0]] + 0.045 * span * u), txt,
                    color=f"C{g[0] % 10}" if len(g) == 1 else "0.15",
                    fontsize=9 if names else 7, va="center",
                    ha="center" if abs(h) < 0.3 else ("left" if h > 0 else "right"))
    for j, (lab, p) in enumerate(pts_extra.items()):
        ax.scatter(*p.T, marker="^", s=30, color=f"C{(j + 6) % 10}", label=lab,
                   depthshade=False)
    # frame labels: in a column left of the drawing on the screen, spread
    # vertically, each with a leader line to its origin
    heights = _spread([o @ up for _, o, _ in fr], 0.09 * span)
    column = float(np.min(pts @ right)) - 0.1 * span
    for (label, o, R), hgt in zip(fr, heights):
        for axis, c in enumerate(("tab:red", "tab:green", "tab:blue")):
            ax.quiver(*o, *(0.8 * L * R[:, axis]), color=c, lw=1.6,
                      arrow_length_ratio=0.2)
        ax.scatter(*o, color="k", s=10)
        at = o + (min(column, o @ right - 0.1 * span) - o @ right) * right \
            + (hgt - o @ up) * up
        ax.plot(*np.c_[o, at + 0.01 * span * right], color="0.55", lw=0.6,
                ls=(0, (2, 2)))
        ax.text(*at, label, fontsize=9, ha="right", va="center")
    mid = 0.5 * (pts.min(0) + pts.max(0))
    half = 0.5 * span + 0.5 * L
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel(_LABELS["x"])
    ax.set_ylabel(_LABELS["y"])
    ax.set_zlabel(_LABELS["z"])
    ax.locator_params(nbins=4)
    ax.view_init(*view)
    if pts_extra:
        ax.legend(loc="upper left")
    if title:
        ax.set_title(title)
    return fig


# ----------------------------------------------------------------------
# Stewart platform geometry (chapter 5)
# ----------------------------------------------------------------------
def stewart_geometry(model=None, *, spring_bottom_z=None, ax=None,
                     view=(18, -62), title=None):
    """3-D drawing of the Stewart platform from its model's parameters.

    Draws, with :func:`manipulator_3d`, the legs between the bottom joints
    ``a_i`` (squares) and the top joints ``b_i`` (dots), the centre of mass
    {M} of the top platform with its axes (where the 6-axis inertial sensor
    sits), and adds the outlines of the two platforms (through the joints)
    and the three 3-axis springs (zig-zag lines from their bottom to their
    top ends).

    Parameters
    ----------
    model : RigidBodyModel, optional
        From :func:`decoupling.plants.stewart_model` (default: the report's
        parameters). Its actuator points and directions give ``b_i`` and
        ``s_i``; ``a_i = b_i - l s_i`` with ``l`` the leg length of
        :data:`decoupling.plants.STEWART_PARAMETERS` scaled to the model.
    spring_bottom_z : float, optional
        Height of the springs' bottom ends [m] relative to {M} (default
        ``STEWART_PARAMETERS["spring_bottom_z"]``); the top ends are the
        model's spring points.
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        A 3-D axes (``projection="3d"``).
    view : (float, float)
        Elevation and azimuth [deg].
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``model`` is not a 6-DoF (spatial)
        :class:`decoupling.plants.RigidBodyModel`, ``spring_bottom_z`` is
        not a real number, or ``view`` is not a pair of real numbers.
    ValueError
        If ``spring_bottom_z`` is not finite or is not below the spring top
        ends, ``view`` is not finite, or ``ax`` is not a 3-D axes.
    """
    from . import plants

    if model is None:
        model = plants.stewart_model()
    if not isinstance(model, plants.RigidBodyModel) or model.ndof != 6:
        raise TypeError(f"model must be a 6-DoF plants.RigidBodyModel (e.g. "
                        f"plants.stewart_model()), got {type(model).__name__}")
    P = plants.STEWART_PARAMETERS
    zb = P["spring_bottom_z"] if spring_bottom_z is None else spring_bottom_z
    zb = float(as_array(zb, "spring_bottom_z", ndim=0))
    b = model.actuator_points
    s = model.actuator_dirs
    # leg length: the report's legs all have the same length; recover it
    # from the default geometry's joint pairs
    leg = float(np.linalg.norm(P["b"] - P["a"], axis=1).mean())
    a = b - leg * s
    tops = np.unique(np.round(model.spring_points, 12), axis=0)
    if np.any(tops[:, 2] <= zb):
        raise ValueError(f"spring_bottom_z must be below the spring top ends "
                         f"(z = {tops[:, 2].min():.4g} m), got {zb:.4g}")
    bottoms = tops.copy()
    bottoms[:, 2] = zb
    fig = manipulator_3d(b, a=a, frames={"{M}": np.zeros(3)},
                         points={"sensor at {M}": np.zeros((1, 3))},
                         ax=ax, view=view, title=title)
    ax = fig.axes[0] if ax is None else ax
    for pts, c in ((a, "0.45"), (b, "0.15")):
        ang = np.arctan2(pts[:, 1], pts[:, 0])
        ring = pts[np.argsort(ang)]
        ring = np.vstack([ring, ring[:1]])
        ax.plot(*ring.T, color=c, lw=0.8, ls="--")
    for k, (p0, p1) in enumerate(zip(bottoms, tops)):
        t = np.linspace(0.0, 1.0, 41)
        wig = np.where((t > 0.15) & (t < 0.85),
                       np.sin(2 * np.pi * 6 * (t - 0.15) / 0.7), 0.0)
        r = 0.004 * wig
        line = p0[None] + t[:, None] * (p1 - p0)[None]
        line[:, 0] += r
        ax.plot(*line.T, color="C7", lw=1.1,
                label="3-axis springs" if k == 0 else None)
    ax.legend(loc="upper left", fontsize=7)
    return fig
