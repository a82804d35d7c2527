"""The report's own formulas and printed tables of section 2, beside the
derivations of :mod:`decoupling.analytic`.

The book's chapter 2 shows each of the report's tables 2.1-2.6 three ways:
as printed, recomputed with the report's own (MATLAB) formulas, and derived
from the energies by :mod:`decoupling.analytic`. This is the book's content,
not the library's: the library derives, this module compares.
"""
from __future__ import annotations

import numbers
from functools import lru_cache

import numpy as np
import sympy as sp

from decoupling._validate import as_bool
from decoupling.analytic import evaluate, matrices, symbols

from .report import compare, markdown_table

__all__ = ["report_formulas", "report_pipeline", "REPORT_TABLES", "report_table",
           "table_markdown", "table_agreement", "equation_markdown"]


# ----------------------------------------------------------------------
# The report's own formulas and tables
# ----------------------------------------------------------------------
def report_formulas(equal_struts: bool = False):
    """The report's matrices as its MATLAB code writes them (section 2.6).

    Copied verbatim, slips included: the (3, 3) entries of ``Cm`` and ``Km``
    read ``c1 ha + (c2 + c3) la`` and ``k1 ha + (k2 + k3) la`` (section
    2.9.1: ``c (ha + 2 la)``, ``k (ha + 2 la)``), which have the units of a
    force, not of a rotational stiffness; the energies give
    ``k1 ha^2 + (k2 + k3) la^2``.

    Parameters
    ----------
    equal_struts : bool
        False: ``k1..k3, c1..c3`` (section 2.6); True: ``k, c``
        (section 2.9.1).

    Returns
    -------
    dict of str -> sympy.ImmutableMatrix, shape (3, 3)
        ``"Mm", "Cm", "Km", "Jm", "Jk"`` (the report's units: [kg, kg m^2],
        damping [N/(m/s)] and stiffness [N/m] by strut, Jacobians [-, m]).

    Raises
    ------
    TypeError
        If ``equal_struts`` is not a bool.
    """
    S = symbols()
    equal_struts = as_bool(equal_struts, "equal_struts")
    if equal_struts:
        (k1, k2, k3), (c1, c2, c3) = (S.k,) * 3, (S.c,) * 3
    else:
        (k1, k2, k3), (c1, c2, c3) = (S.k1, S.k2, S.k3), (S.c1, S.c2, S.c3)
    ha, la = S.ha, S.la
    return {
        "Mm": sp.ImmutableMatrix(sp.diag(S.m, S.m, S.I)),
        "Cm": sp.ImmutableMatrix([[c1, 0, c1 * ha], [0, c2 + c3, 0],
                                  [c1 * ha, 0, c1 * ha + (c2 + c3) * la]]),
        "Km": sp.ImmutableMatrix([[k1, 0, k1 * ha], [0, k2 + k3, 0],
                                  [k1 * ha, 0, k1 * ha + (k2 + k3) * la]]),
        "Jm": sp.ImmutableMatrix([[1, 0, ha], [0, 1, -la], [0, 1, la]]),
        "Jk": sp.ImmutableMatrix([[1, 0, 0], [0, 1, -la], [0, 1, la]]),
    }


def report_pipeline(Mm, Cm, Km, Jm, Jk):
    """The report's chain of transformations (sections 2.6 and 2.8).

    ``Mt = Jm^{-T} Mm Jm^{-1}`` (and ``Ct``, ``Kt``), then
    ``Mk = Jk^T Mt Jk`` (and ``Ck``, ``Kk``).

    Parameters
    ----------
    Mm, Cm, Km : sympy.Matrix or array_like, shape (3, 3)
        Matrices at {M}.
    Jm, Jk : sympy.Matrix or array_like, shape (3, 3)
        Jacobians at {M} and {K}; ``Jm`` must be invertible.

    Returns
    -------
    dict of str -> sympy.ImmutableMatrix
        ``"Mm", "Cm", "Km", "Mt", "Ct", "Kt", "Mk", "Ck", "Kk"``.

    Raises
    ------
    TypeError
        If an argument is not a matrix (sympy's ``Matrix`` cannot read it).
    ValueError
        If a matrix is ragged or not 3 x 3, has a NaN or infinite entry,
        or ``Jm`` is singular.
    """
    mats = {}
    for name, A in (("Mm", Mm), ("Cm", Cm), ("Km", Km), ("Jm", Jm), ("Jk", Jk)):
        try:
            A = sp.Matrix(A)
        except TypeError as exc:
            raise TypeError(f"{name} must be a 3 x 3 matrix: "
                            f"{str(exc).strip()}") from None
        except ValueError as exc:
            raise ValueError(f"{name} must be a 3 x 3 matrix: "
                            f"{str(exc).strip()}") from None
        if A.shape != (3, 3):
            raise ValueError(f"{name} must be 3 x 3, got {A.shape}")
        if A.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
            raise ValueError(f"{name} must have finite entries (found NaN or "
                             "an infinity)")
        mats[name] = A
    if sp.simplify(mats["Jm"].det()) == 0:
        raise ValueError("Jm must be invertible")
    iJ = mats["Jm"].inv()
    out = {n: sp.ImmutableMatrix(mats[n]) for n in ("Mm", "Cm", "Km")}
    for X in ("M", "C", "K"):
        t = sp.simplify(iJ.T * mats[X + "m"] * iJ)
        out[X + "t"] = sp.ImmutableMatrix(t)
        out[X + "k"] = sp.ImmutableMatrix(sp.simplify(mats["Jk"].T * t * mats["Jk"]))
    return out


@lru_cache(maxsize=None)
def _report_pipeline_cached():
    return report_pipeline(**report_formulas(equal_struts=False))


#: The report's printed tables of section 2: number -> (matrix name, the
#: report's label, the printed values).
REPORT_TABLES = {
    "2.1": ("Mt", "M_t", np.array([[400.0, 340.0, -340.0],
                                   [340.0, 504.0, -304.0],
                                   [-340.0, -304.0, 504.0]])),
    "2.2": ("Kt", "K_t", np.array([[15000.0, 0.0, 0.0],
                                   [0.0, 24412.5, -9412.5],
                                   [0.0, -9412.5, 24412.5]])),
    "2.3": ("Mm", "M_{\\{M\\}}", np.array([[400.0, 0.0, 0.0],
                                          [0.0, 400.0, 0.0],
                                          [0.0, 0.0, 115.0]])),
    "2.4": ("Km", "K_{\\{M\\}}", np.array([[15000.0, 0.0, 12750.0],
                                          [0.0, 30000.0, 0.0],
                                          [12750.0, 0.0, 27750.0]])),
    "2.5": ("Mk", "M_{\\{K\\}}", np.array([[400.0, 0.0, -340.0],
                                          [0.0, 400.0, 0.0],
                                          [-340.0, 0.0, 404.0]])),
    "2.6": ("Kk", "K_{\\{K\\}}", np.array([[15000.0, 0.0, 0.0],
                                          [0.0, 30000.0, 0.0],
                                          [0.0, 0.0, 16912.5]])),
}

_TABLE_FRAMES = {"Mt": ("L", 0), "Kt": ("L", 2), "Mm": ("M", 0),
                 "Km": ("M", 2), "Mk": ("K", 0), "Kk": ("K", 2)}


def report_table(number: str, **params) -> dict:
    """One of the report's tables 2.1 to 2.6, three ways.

    Parameters
    ----------
    number : {"2.1", "2.2", "2.3", "2.4", "2.5", "2.6"}
    **params : float
        Parameters for the recomputations (see :func:`parameters`); the
        chapter-1 values by default (``h = 1.7``, ``ha = h/2``), which are
        the ones the report's tables were computed with.

    Returns
    -------
    dict
        ``"name"`` (the report's MATLAB variable), ``"label"`` (LaTeX),
        ``"printed"`` (the report's values, ndarray (3, 3)),
        ``"reproduced"`` (the report's own formulas
        :func:`report_formulas` through :func:`report_pipeline`),
        ``"derived"`` (this module's matrices from the energies, in the
        same frame).

    Raises
    ------
    TypeError
        If ``number`` is not a string; for an unknown parameter name or a
        non-numeric value (see :func:`parameters`).
    ValueError
        For an unknown table number or a bad parameter value (see
        :func:`parameters`).
    """
    if not isinstance(number, str):
        raise TypeError(f"number must be a str, one of {sorted(REPORT_TABLES)}, "
                        f"got {type(number).__name__}")
    if number not in REPORT_TABLES:
        raise ValueError(f"number must be one of {sorted(REPORT_TABLES)}, got "
                         f"{number!r}")
    name, label, printed = REPORT_TABLES[number]
    rep = _report_pipeline_cached()
    frame, which = _TABLE_FRAMES[name]
    derived = matrices(frame, equal_struts=True)[which]
    return {"name": name, "label": label, "printed": printed.copy(),
            "reproduced": evaluate(rep[name], **params),
            "derived": evaluate(derived, **params)}


def table_markdown(number: str, **params) -> str:
    """A report table beside its recomputations, as one Markdown table.

    One row per entry of the upper triangle (the matrices are symmetric),
    three columns: printed, the report's formulas recomputed, the energies.

    Parameters
    ----------
    number : str
        See :func:`report_table`.
    **params : float
        See :func:`parameters`.

    Returns
    -------
    str
        A Markdown table (nothing else, so that it fits a ``{table}``
        directive); :func:`table_agreement` gives the sentence.

    Raises
    ------
    TypeError, ValueError
        As :func:`report_table`: for a ``number`` that is not a string or
        not a table, and for bad parameters.
    """
    t = report_table(number, **params)
    rows = [[f"({i + 1},{j + 1})", t["printed"][i, j], t["reproduced"][i, j],
             t["derived"][i, j]] for i in range(3) for j in range(i, 3)]
    return markdown_table(rows, ["entry", "report (printed)",
                                 "report's formula, recomputed",
                                 "from the energies"], sig=6)


def table_agreement(number: str, *, decimals: int = 1, **params) -> str:
    """How the recomputations of a report table agree with it, in words.

    Parameters
    ----------
    number : str
        See :func:`report_table`.
    decimals : int
        Printed precision of the report (one decimal in section 2).
    **params : float
        See :func:`parameters`.

    Returns
    -------
    str
        One Markdown sentence (from :func:`decoupling_book.report.compare`).

    Raises
    ------
    TypeError
        If ``decimals`` is not an integer; as :func:`report_table` for
        ``number`` and the parameters.
    ValueError
        If ``decimals < 0``; as :func:`report_table` for ``number`` and the
        parameters.
    """
    t = report_table(number, **params)
    rep = compare(t["reproduced"], t["printed"], decimals=decimals)
    der = compare(t["derived"], t["printed"], decimals=decimals)
    return (f"*Table {number}: the report's formula, recomputed, {rep['text']}; "
            f"the matrix from the energies {der['text']}.*\n")


def equation_markdown(lhs: str, rhs, label: str | None = None, *,
                      relation: str = "=") -> str:
    """A display equation ``lhs = latex(rhs)`` as MyST Markdown.

    Parameters
    ----------
    lhs : str
        LaTeX of the left-hand side.
    rhs : sympy object, number or str
        Right-hand side; sympy objects and numbers go through
        :func:`sympy.latex` (matrices with square brackets), strings are
        LaTeX already.
    label : str, optional
        Equation label (MyST ``$$ ... $$ (label)``), cited with the MyST
        ``eq`` role.
    relation : str
        LaTeX of the relation between the sides (``"="``, ``r"\\iff"``...).

    Returns
    -------
    str

    Raises
    ------
    TypeError
        If ``lhs`` or ``relation`` is not a string, or ``label`` is neither
        a string nor ``None``, or ``rhs`` is neither a string, a sympy
        object nor a number.
    """
    if not isinstance(lhs, str):
        raise TypeError(f"lhs must be a LaTeX string, got {type(lhs).__name__}")
    if label is not None and not isinstance(label, str):
        raise TypeError(f"label must be a str or None, got {type(label).__name__}")
    if not isinstance(rhs, (str, sp.Basic, sp.MatrixBase, numbers.Number)) \
            or isinstance(rhs, (bool, np.bool_)):
        raise TypeError(f"rhs must be a sympy object, a number or a LaTeX "
                        f"string, got {type(rhs).__name__}")
    if not isinstance(relation, str):
        raise TypeError(f"relation must be a LaTeX string, got "
                        f"{type(relation).__name__}")
    body = rhs if isinstance(rhs, str) else sp.latex(rhs, mat_delim="[")
    tail = f" ({label})" if label else ""
    return f"$$\n{lhs} {relation} {body}\n$${tail}\n"
