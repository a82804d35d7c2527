"""Symbolic (sympy) derivations of the gravimeter's mass, damping and
stiffness matrices and of its transfer functions (report section 2).

Derivation
----------
The gravimeter is a rigid brick (mass ``m``, inertia ``I`` about its centre
of mass) on three struts, each an axial spring ``k_i``, damper ``c_i`` and
force actuator ``tau_i`` in parallel (report section 1.2, chapter 1 of the
book). In the frame {M} at the centre of mass (``x`` right, ``y`` up,
``Rz`` counter-clockwise), strut 1 is horizontal with its body end at
``(-l/2, -h_a)``, struts 2 and 3 are vertical with body ends at
``(-l_a, -h/2)`` and ``(+l_a, -h/2)``; each strut has a rest length
``d_eq`` and its ground end at ``b_i - d_eq s_i``.

Nothing below is typed in by hand: :func:`strut_elongations` writes the
*exact* (nonlinear) length change of each strut for a finite rigid motion
``q = [x, y, Rz]`` of the body, and

* the Jacobian ``J_{M}`` is the derivative of those elongations at rest;
* ``K``, ``C`` and ``M`` at {M} are the Hessians, at rest, of the potential
  energy ``V = 1/2 sum k_i e_i^2``, of Rayleigh's dissipation function
  ``D = 1/2 sum c_i e_i'^2`` and of the kinetic energy
  ``T = 1/2 m (x'^2 + y'^2) + 1/2 I Rz'^2`` (Lagrange's equations, linearised);
* the matrices in another set of coordinates ``X_F = T_F X_M`` (a point
  frame, or the strut elongations ``L = J_{M} X_M``) follow by congruence,
  ``M_F = T_F^{-T} M T_F^{-1}`` (the same for ``C``, ``K``).

:func:`jacobian` also gives the direct geometric formula (rows
``[s_i, (b_i - p) x s_i]``) so that the two routes can be checked against
each other, and against the numeric plant of :mod:`decoupling.plants`.

Frames
------
``"M"``
    Centre of mass, coordinates ``X_{M} = [x, y, Rz]`` [m, m, rad].
``"K"``
    The point where the stiffness matrix is diagonal (the *stiffness
    centre*, :func:`stiffness_centre`; ``(0, -h_a)`` for equal struts),
    axes parallel to {M}.
``"L"``
    Strut coordinates ``L = [L1, L2, L3]`` [m] (the report's subscript
    ``t``: ``Mt``, ``Ct``, ``Kt``).
``(px, py)``
    Any point of the body (sympy expressions or numbers) [m].

Every symbolic result is a :class:`sympy.ImmutableMatrix`; :func:`evaluate`
substitutes the numeric parameters (by default the chapter-1 values of
:data:`decoupling.plants.GRAVIMETER_PARAMETERS`) and returns numpy arrays.
"""
from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np
import sympy as sp

from ._validate import as_bool, as_frequencies, as_nonnegative, as_positive

__all__ = [
    "GravimeterSymbols",
    "symbols",
    "strut_geometry",
    "strut_elongations",
    "frame_origin",
    "frame_transform",
    "jacobian",
    "energies",
    "mass_matrix",
    "damping_matrix",
    "stiffness_matrix",
    "matrices",
    "dynamic_stiffness",
    "transfer_matrix",
    "sensor_jacobian",
    "stiffness_centre",
    "diagonal_conditions",
    "solutions_latex",
    "length_degree",
    "parameters",
    "evaluate",
    "frequency_response",
    "plant_frequency_response",
    "poles",
    "characteristic_polynomial",
]


# ----------------------------------------------------------------------
# Symbols and geometry
# ----------------------------------------------------------------------
class GravimeterSymbols(NamedTuple):
    """The sympy symbols of the gravimeter model.

    Use :func:`symbols` (always the same objects); each parameter is also
    an attribute (and a tuple entry, in this order).

    Parameters
    ----------
    l, h, la, ha, deq : sympy.Symbol
        Lengths [m]: the brick, the strut positions, the strut rest length.
    m : sympy.Symbol
        Mass [kg].
    I : sympy.Symbol
        Inertia about the centre of mass [kg m^2].
    k, c : sympy.Symbol
        Stiffness [N/m] and damping [N/(m/s)] of equal struts.
    k1, k2, k3, c1, c2, c3 : sympy.Symbol
        Per-strut stiffnesses [N/m] and dampings [N/(m/s)].
    s : sympy.Symbol
        Laplace variable [rad/s].
    x, y, Rz : sympy.Symbol
        Generalised coordinates [m, m, rad].
    xd, yd, Rzd : sympy.Symbol
        Generalised velocities [m/s, m/s, rad/s].
    px, py : sympy.Symbol
        A point of the body [m].

    Raises
    ------
    TypeError
        If a field is missing or unknown (the tuple's constructor); the
        values themselves are not checked.
    """

    l: sp.Symbol
    h: sp.Symbol
    la: sp.Symbol
    ha: sp.Symbol
    deq: sp.Symbol
    m: sp.Symbol
    I: sp.Symbol  # noqa: E741
    k: sp.Symbol
    c: sp.Symbol
    k1: sp.Symbol
    k2: sp.Symbol
    k3: sp.Symbol
    c1: sp.Symbol
    c2: sp.Symbol
    c3: sp.Symbol
    s: sp.Symbol
    x: sp.Symbol
    y: sp.Symbol
    Rz: sp.Symbol
    xd: sp.Symbol
    yd: sp.Symbol
    Rzd: sp.Symbol
    px: sp.Symbol
    py: sp.Symbol


@lru_cache(maxsize=None)
def symbols() -> GravimeterSymbols:
    """The model's symbols (always the same objects).

    ``ha`` is only *real* (the actuator may sit at the centre of mass's
    height, ``ha = 0``, or above it); the other geometric and physical
    parameters are positive.

    Returns
    -------
    GravimeterSymbols

    Raises
    ------
    None
        It takes no input and raises nothing of its own.
    """
    pos = dict(positive=True)
    return GravimeterSymbols(
        l=sp.Symbol("l", **pos), h=sp.Symbol("h", **pos),
        la=sp.Symbol("l_a", **pos), ha=sp.Symbol("h_a", real=True),
        deq=sp.Symbol("d_eq", **pos),
        m=sp.Symbol("m", **pos), I=sp.Symbol("I", **pos),
        k=sp.Symbol("k", **pos), c=sp.Symbol("c", **pos),
        k1=sp.Symbol("k_1", **pos), k2=sp.Symbol("k_2", **pos),
        k3=sp.Symbol("k_3", **pos),
        c1=sp.Symbol("c_1", **pos), c2=sp.Symbol("c_2", **pos),
        c3=sp.Symbol("c_3", **pos),
        s=sp.Symbol("s"),
        x=sp.Symbol("x", real=True), y=sp.Symbol("y", real=True),
        Rz=sp.Symbol("R_z", real=True),
        xd=sp.Symbol(r"\dot{x}", real=True), yd=sp.Symbol(r"\dot{y}", real=True),
        Rzd=sp.Symbol(r"\dot{R}_z", real=True),
        px=sp.Symbol("p_x", real=True), py=sp.Symbol("p_y", real=True),
    )


def _strut_constants(equal_struts: bool):
    S = symbols()
    equal_struts = as_bool(equal_struts, "equal_struts")
    if equal_struts:
        return (S.k, S.k, S.k), (S.c, S.c, S.c)
    return (S.k1, S.k2, S.k3), (S.c1, S.c2, S.c3)


def strut_geometry():
    """Body ends and unit directions of the three struts, in {M}.

    Returns
    -------
    b : sympy.ImmutableMatrix, shape (3, 2)
        Body-side joints [m]: ``(-l/2, -h_a)``, ``(-l_a, -h/2)``,
        ``(l_a, -h/2)``.
    s : sympy.ImmutableMatrix, shape (3, 2)
        Unit directions [-]: ``+x``, ``+y``, ``+y`` (a positive force
        extends the strut and pushes the body away from the ground).

    Raises
    ------
    None
        It takes no input and raises nothing of its own.
    """
    S = symbols()
    b = sp.ImmutableMatrix([[-S.l / 2, -S.ha], [-S.la, -S.h / 2],
                            [S.la, -S.h / 2]])
    s = sp.ImmutableMatrix([[1, 0], [0, 1], [0, 1]])
    return b, s


def _coords():
    S = symbols()
    return sp.ImmutableMatrix([S.x, S.y, S.Rz]), \
        sp.ImmutableMatrix([S.xd, S.yd, S.Rzd])


@lru_cache(maxsize=None)
def strut_elongations():
    """Exact length change of each strut for a finite motion of the body.

    The body point ``b_i`` moves to ``t + R(Rz) b_i`` (``t = [x, y]``,
    ``R`` the counter-clockwise rotation); the ground end stays at
    ``a_i = b_i - d_eq s_i``. The elongation is
    ``e_i = |t + R b_i - a_i| - d_eq``.

    Returns
    -------
    sympy.ImmutableMatrix, shape (3, 1)
        ``e(x, y, Rz)`` [m], nonlinear in the coordinates.

    Raises
    ------
    None
        It takes no input and raises nothing of its own.
    """
    S = symbols()
    b, s = strut_geometry()
    R = sp.Matrix([[sp.cos(S.Rz), -sp.sin(S.Rz)], [sp.sin(S.Rz), sp.cos(S.Rz)]])
    t = sp.Matrix([S.x, S.y])
    e = []
    for i in range(3):
        bi, si = b[i, :].T, s[i, :].T
        d = t + R * bi - (bi - S.deq * si)
        e.append(sp.sqrt(d.dot(d)) - S.deq)
    return sp.ImmutableMatrix(e)


# ----------------------------------------------------------------------
# Frames
# ----------------------------------------------------------------------
def _as_frame(frame):
    if isinstance(frame, str):
        if frame not in ("M", "K", "L"):
            raise ValueError(f"frame must be 'M', 'K', 'L' or a point (px, py), "
                             f"got {frame!r}")
        return frame
    if isinstance(frame, (tuple, list)) and len(frame) == 2:
        try:
            return tuple(sp.sympify(v) for v in frame)
        except (sp.SympifyError, TypeError):
            pass
    raise TypeError(f"frame must be 'M', 'K', 'L' or a point (px, py), got "
                    f"{frame!r}")


def frame_origin(frame="M", equal_struts: bool = True):
    """Origin of a point frame, in {M}.

    Parameters
    ----------
    frame : {"M", "K"} or tuple (px, py)
    equal_struts : bool
        Equal strut stiffnesses ``k`` (True) or ``k1, k2, k3`` (False); this
        moves the stiffness centre.

    Returns
    -------
    sympy.ImmutableMatrix, shape (2, 1)
        ``[px, py]`` [m].

    Raises
    ------
    ValueError
        For ``frame="L"`` (strut coordinates have no origin) or an unknown
        name.
    TypeError
        For a frame that is neither a name nor a pair, or (``frame="K"``) a
        non-bool ``equal_struts``.
    """
    frame = _as_frame(frame)
    if frame == "M":
        return sp.ImmutableMatrix([0, 0])
    if frame == "K":
        return stiffness_centre(equal_struts)
    if frame == "L":
        raise ValueError("frame 'L' (strut coordinates) has no origin")
    return sp.ImmutableMatrix(frame)


def frame_transform(frame="M", equal_struts: bool = True):
    """Matrix ``T`` with ``X_F = T X_M`` (small motions).

    For a point frame at ``p``: the displacement of ``p`` and the rotation,
    ``T = [[1, 0, -py], [0, 1, px], [0, 0, 1]]``. For ``"L"``: the strut
    Jacobian ``J_{M}`` (``L = J_{M} X_M``).

    Parameters
    ----------
    frame : {"M", "K", "L"} or tuple (px, py)
        See the module docstring; a point is in [m].
    equal_struts : bool
        Equal ``k`` (True) or ``k1, k2, k3`` (False); moves {K}.

    Returns
    -------
    sympy.ImmutableMatrix, shape (3, 3)
        [-] on the diagonal, lever arms [m] in the last column.

    Raises
    ------
    ValueError, TypeError
        For an unknown frame (see :func:`frame_origin`), or ``TypeError``
        for a non-bool ``equal_struts`` with ``frame="K"``.
    """
    frame = _as_frame(frame)
    if frame == "L":
        return jacobian("M")
    p = frame_origin(frame, equal_struts)
    return sp.ImmutableMatrix([[1, 0, -p[1]], [0, 1, p[0]], [0, 0, 1]])


def jacobian(frame="M", method: str = "geometry", equal_struts: bool = True):
    """Strut Jacobian ``J_F``: ``dL = J_F dX_F`` and ``F_F = J_F^T tau``.

    Parameters
    ----------
    frame : {"M", "K"} or tuple (px, py)
        Frame whose coordinates ``X_F`` the Jacobian acts on.
    method : {"geometry", "formula"}
        ``"geometry"``: derivative at rest of the exact elongations
        (:func:`strut_elongations`), moved to the frame with
        ``J_F = J_M T_F^{-1}``. ``"formula"``: the rows
        ``[s_i, (b_i - p) x s_i]`` written directly at the frame's origin
        ``p`` (planar cross product ``u_x v_y - u_y v_x``).
    equal_struts : bool
        Only matters for ``frame="K"`` (position of the stiffness centre).

    Returns
    -------
    sympy.ImmutableMatrix, shape (3, 3)
        Rows are struts; columns ``x, y, Rz`` [-, -, m].

    Raises
    ------
    ValueError
        For an unknown method or frame (``"L"`` has no Jacobian: it is the
        strut space itself).
    TypeError
        For a frame that is neither a name nor a pair, or (``frame="K"``) a
        non-bool ``equal_struts``.
    """
    if method not in ("geometry", "formula"):
        raise ValueError(f"method must be 'geometry' or 'formula', got {method!r}")
    frame = _as_frame(frame)
    if frame == "L":
        raise ValueError("frame must be 'M', 'K' or a point: 'L' is the strut "
                         "space (its Jacobian is the identity)")
    if method == "formula":
        b, s = strut_geometry()
        p = frame_origin(frame, equal_struts)
        rows = []
        for i in range(3):
            r = b[i, :] - p.T
            rows.append([s[i, 0], s[i, 1], r[0] * s[i, 1] - r[1] * s[i, 0]])
        return sp.ImmutableMatrix(rows)
    JM = _jacobian_M()
    if frame == "M":
        return JM
    return sp.ImmutableMatrix(sp.simplify(JM * frame_transform(frame, equal_struts).inv()))


@lru_cache(maxsize=None)
def _jacobian_M():
    q, _ = _coords()
    e = strut_elongations()
    at_rest = {qi: 0 for qi in q}
    return sp.ImmutableMatrix(sp.simplify(e.jacobian(q).subs(at_rest)))


# ----------------------------------------------------------------------
# Energies and matrices
# ----------------------------------------------------------------------
def energies(equal_struts: bool = True):
    """Kinetic energy, potential energy and dissipation function.

    Parameters
    ----------
    equal_struts : bool
        Equal ``k, c`` (True) or ``k1..k3, c1..c3`` (False).

    Returns
    -------
    T, V, D : sympy.Expr
        ``T = 1/2 m (xd^2 + yd^2) + 1/2 I Rzd^2`` [J];
        ``V = 1/2 sum k_i e_i(q)^2`` [J] with the exact elongations;
        ``D = 1/2 sum c_i (grad e_i(q) . qd)^2`` [W].

    Raises
    ------
    TypeError
        If ``equal_struts`` is not a bool.
    """
    return _energies(as_bool(equal_struts, "equal_struts"))


@lru_cache(maxsize=None)
def _energies(equal_struts: bool):
    S = symbols()
    kk, cc = _strut_constants(equal_struts)
    q, qd = _coords()
    e = strut_elongations()
    T = sp.Rational(1, 2) * S.m * (S.xd ** 2 + S.yd ** 2) + \
        sp.Rational(1, 2) * S.I * S.Rzd ** 2
    V = sum(sp.Rational(1, 2) * kk[i] * e[i] ** 2 for i in range(3))
    grad = e.jacobian(q)
    D = sum(sp.Rational(1, 2) * cc[i] * (grad[i, :] * qd)[0] ** 2 for i in range(3))
    return T, V, D


@lru_cache(maxsize=None)
def _matrices_M(equal_struts: bool):
    q, qd = _coords()
    T, V, D = _energies(equal_struts)
    rest = {qi: 0 for qi in q}
    M = sp.hessian(T, qd)
    K = sp.hessian(V, q).subs(rest)
    C = sp.hessian(D, qd).subs(rest)
    return tuple(sp.ImmutableMatrix(sp.simplify(A)) for A in (M, C, K))


@lru_cache(maxsize=None)
def _matrices(frame, equal_struts):
    M, C, K = _matrices_M(equal_struts)
    if frame == "M":
        return M, C, K
    Ti = frame_transform(frame, equal_struts).inv()
    return tuple(sp.ImmutableMatrix(sp.simplify(Ti.T * A * Ti)) for A in (M, C, K))


def matrices(frame="M", equal_struts: bool = True):
    """Mass, damping and stiffness matrices in a frame, from the energies.

    Parameters
    ----------
    frame : {"M", "K", "L"} or tuple (px, py)
        See the module docstring.
    equal_struts : bool
        Equal ``k, c`` (True) or ``k1..k3, c1..c3`` (False).

    Returns
    -------
    M, C, K : sympy.ImmutableMatrix, shape (3, 3)
        Units by block: [kg, kg m, kg m^2], [N/(m/s), N/(rad/s),
        N m/(rad/s)], [N/m, N/rad, N m/rad] for point frames; [kg], [N/(m/s)],
        [N/m] for ``"L"``.

    Raises
    ------
    ValueError, TypeError
        For an unknown frame or a non-bool ``equal_struts``.
    """
    frame = _as_frame(frame)
    return _matrices(frame, as_bool(equal_struts, "equal_struts"))


def mass_matrix(frame="M", equal_struts: bool = True):
    """Mass matrix in a frame (see :func:`matrices`).

    Parameters
    ----------
    frame : {"M", "K", "L"} or tuple (px, py)
        See the module docstring; a point is in [m].
    equal_struts : bool
        Equal ``k, c`` (True) or ``k1..k3, c1..c3`` (False).

    Returns
    -------
    sympy.ImmutableMatrix, shape (3, 3)
        [kg, kg m, kg m^2] for point frames, [kg] for ``"L"``.

    Raises
    ------
    ValueError, TypeError
        As :func:`matrices`: for an unknown frame or a non-bool
        ``equal_struts``.
    """
    return matrices(frame, equal_struts)[0]


def damping_matrix(frame="M", equal_struts: bool = True):
    """Damping matrix in a frame (see :func:`matrices`).

    Parameters
    ----------
    frame : {"M", "K", "L"} or tuple (px, py)
        See the module docstring; a point is in [m].
    equal_struts : bool
        Equal ``k, c`` (True) or ``k1..k3, c1..c3`` (False).

    Returns
    -------
    sympy.ImmutableMatrix, shape (3, 3)
        [N/(m/s), N/(rad/s), N m/(rad/s)] for point frames,
        [N/(m/s)] for ``"L"``.

    Raises
    ------
    ValueError, TypeError
        As :func:`matrices`: for an unknown frame or a non-bool
        ``equal_struts``.
    """
    return matrices(frame, equal_struts)[1]


def stiffness_matrix(frame="M", equal_struts: bool = True):
    """Stiffness matrix in a frame (see :func:`matrices`).

    Parameters
    ----------
    frame : {"M", "K", "L"} or tuple (px, py)
        See the module docstring; a point is in [m].
    equal_struts : bool
        Equal ``k, c`` (True) or ``k1..k3, c1..c3`` (False).

    Returns
    -------
    sympy.ImmutableMatrix, shape (3, 3)
        [N/m, N/rad, N m/rad] for point frames, [N/m] for
        ``"L"``.

    Raises
    ------
    ValueError, TypeError
        As :func:`matrices`: for an unknown frame or a non-bool
        ``equal_struts``.
    """
    return matrices(frame, equal_struts)[2]


def dynamic_stiffness(frame="M", equal_struts: bool = True):
    """``Z(s) = M s^2 + C s + K`` in a frame.

    The equation of motion in the frame's coordinates is
    ``Z(s) X_F(s) = F_F(s)``; in ``"L"``: ``Z(s) L(s) = tau(s)``.

    Parameters
    ----------
    frame : {"M", "K", "L"} or tuple (px, py)
        See the module docstring; a point is in [m].
    equal_struts : bool
        Equal ``k, c`` (True) or ``k1..k3, c1..c3`` (False).

    Returns
    -------
    sympy.ImmutableMatrix, shape (3, 3)
        Polynomial in ``symbols().s`` ([N/m, N/rad, N m/rad] by block for
        point frames, [N/m] for ``"L"``, like the stiffness).

    Raises
    ------
    ValueError, TypeError
        As :func:`matrices`: for an unknown frame or a non-bool
        ``equal_struts``.
    """
    s = symbols().s
    M, C, K = matrices(frame, equal_struts)
    return sp.ImmutableMatrix(M * s ** 2 + C * s + K)


def transfer_matrix(frame="M", equal_struts: bool = True, acceleration: bool = True):
    """Symbolic transfer matrix ``s^2 Z(s)^{-1}`` (or ``Z(s)^{-1}``).

    Parameters
    ----------
    frame : {"M", "K", "L"} or tuple (px, py)
        See the module docstring; a point is in [m].
    equal_struts : bool
        Equal ``k, c`` (True) or ``k1..k3, c1..c3`` (False).
    acceleration : bool
        True: from generalised forces to accelerations (what the report's
        ``Gt = s^2 inv(Mt s^2 + Ct s + Kt)`` computes); False: to
        displacements.

    Returns
    -------
    sympy.ImmutableMatrix, shape (3, 3)
        Rational functions of ``s`` (adjugate over determinant, each entry
        cancelled): [m/s^2/N, rad/s^2/N, m/s^2/(N m), rad/s^2/(N m)] by
        block for point frames, [m/s^2/N] for ``"L"``, or the same
        without the ``/s^2`` for displacements.

    Raises
    ------
    TypeError
        If ``acceleration`` or ``equal_struts`` is not a bool, or the frame
        is neither a name nor a pair (see :func:`matrices`).
    ValueError
        For an unknown frame name (see :func:`matrices`).
    """
    acceleration = as_bool(acceleration, "acceleration")
    s = symbols().s
    Z = sp.Matrix(dynamic_stiffness(frame, equal_struts))
    det = sp.factor(Z.det())
    G = Z.adjugate() / det
    if acceleration:
        G = G * s ** 2
    return sp.ImmutableMatrix(G.applyfunc(sp.cancel))


def sensor_jacobian():
    """Accelerometer Jacobian at {M}: ``[Ax1, Ay1, Ax2, Ay2] = P Xdd_M``.

    Accelerometer 1 at the bottom-left corner ``(-l/2, -h/2)``, 2 at the top
    centre ``(0, h/2)``; a body point ``p`` moves by
    ``[x - p_y Rz, y + p_x Rz]``.

    Returns
    -------
    sympy.ImmutableMatrix, shape (4, 3)
        Columns ``x, y, Rz`` [-, -, m].

    Raises
    ------
    None
        It takes no input and raises nothing of its own.
    """
    S = symbols()
    rows = []
    for px, py in ((-S.l / 2, -S.h / 2), (0, S.h / 2)):
        rows += [[1, 0, -py], [0, 1, px]]
    return sp.ImmutableMatrix(rows)


# ----------------------------------------------------------------------
# Diagonal frames
# ----------------------------------------------------------------------
def _offdiag(A):
    return [A[i, j] for i in range(3) for j in range(i + 1, 3)]


def stiffness_centre(equal_struts: bool = True):
    """The point of the body where the stiffness matrix is diagonal.

    Solves ``K_P[i, j] = 0`` (``i != j``) for ``p = (px, py)`` with
    ``K_P = T(p)^{-T} K_M T(p)^{-1}``.

    Parameters
    ----------
    equal_struts : bool
        Equal ``k`` (True) or ``k1, k2, k3`` (False).

    Returns
    -------
    sympy.ImmutableMatrix, shape (2, 1)
        ``[px, py]`` [m]; ``(0, -h_a)`` for equal struts.

    Raises
    ------
    TypeError
        If ``equal_struts`` is not a bool.
    ValueError
        If the solution is not unique (it is unique for the model's
        positive stiffnesses).
    """
    return _stiffness_centre(as_bool(equal_struts, "equal_struts"))


@lru_cache(maxsize=None)
def _stiffness_centre(equal_struts: bool):
    S = symbols()
    K = stiffness_matrix((S.px, S.py), equal_struts)
    sol = sp.solve([e for e in _offdiag(K) if e != 0], [S.px, S.py], dict=True)
    if len(sol) != 1:
        raise ValueError(f"no unique stiffness centre: {sol}")
    return sp.ImmutableMatrix([sp.simplify(sol[0][S.px]), sp.simplify(sol[0][S.py])])


def diagonal_conditions(equal_struts: bool = True):
    """Where the mass and the stiffness matrices are diagonal.

    Parameters
    ----------
    equal_struts : bool
        Equal ``k, c`` (True) or ``k1..k3, c1..c3`` (False).

    Returns
    -------
    dict
        ``"mass"``: solutions ``{px, py}`` [m] of ``M_P`` off-diagonal ``= 0``;
        ``"stiffness"``: the same for ``K_P``; ``"both"``: solutions
        ``{px, py, ha}`` making both diagonal in the same frame (a list of
        dicts, as :func:`sympy.solve` returns them). For equal struts
        ``both == [{px: 0, py: 0, ha: 0}]``: the horizontal actuator must be
        at the height of the centre of mass (report section 1.12.3).

    Raises
    ------
    TypeError
        If ``equal_struts`` is not a bool.
    """
    S = symbols()
    equal_struts = as_bool(equal_struts, "equal_struts")
    M, _, K = matrices((S.px, S.py), equal_struts)
    om = [e for e in _offdiag(M) if e != 0]
    ok = [e for e in _offdiag(K) if e != 0]
    return {
        "mass": sp.solve(om, [S.px, S.py], dict=True),
        "stiffness": sp.solve(ok, [S.px, S.py], dict=True),
        "both": sp.solve(om + ok, [S.px, S.py, S.ha], dict=True),
    }


def solutions_latex(solutions) -> str:
    """LaTeX of a list of :func:`sympy.solve` solutions (dicts).

    Parameters
    ----------
    solutions : list of dict
        E.g. ``diagonal_conditions()["both"]``.

    Returns
    -------
    str
        ``\\{p_x = 0, ...\\}`` per solution, joined by commas;
        ``\\varnothing`` for no solution.

    Raises
    ------
    TypeError
        If ``solutions`` is not a list of dicts.
    """
    if not isinstance(solutions, (list, tuple)) or \
            not all(isinstance(s, dict) for s in solutions):
        raise TypeError("solutions must be a list of dicts, as sympy.solve(..., "
                        "dict=True) returns them")
    if not solutions:
        return r"\varnothing"
    parts = []
    for sol in solutions:
        inner = r",\ ".join(f"{sp.latex(k)} = {sp.latex(v)}"
                            for k, v in sorted(sol.items(), key=lambda kv: str(kv[0])))
        parts.append(r"\left\{" + inner + r"\right\}")
    return r",\ ".join(parts)


def length_degree(expr):
    """Degree of an expression under a change of the unit of length.

    Scales every length (``l, h, la, ha, deq, px, py``) by ``lambda`` and the
    inertia ``I`` [kg m^2] by ``lambda^2``. A dimensionally consistent
    expression scales as ``lambda^n``: ``n`` is its power of metres. An
    expression that adds terms of different dimensions has no such ``n``.

    Parameters
    ----------
    expr : sympy.Expr or sympy.Matrix
        For a matrix the degree is computed entry by entry.

    Returns
    -------
    int or None, or ndarray of object (same shape as the matrix)
        ``None`` for a dimensionally inconsistent entry (and for zero).

    Raises
    ------
    TypeError
        If ``expr`` is not a sympy expression or matrix.

    Examples
    --------
    >>> S = symbols()
    >>> length_degree(S.k * S.ha ** 2 + 2 * S.k * S.la ** 2)
    2
    >>> length_degree(S.k * S.ha + 2 * S.k * S.la ** 2) is None
    True
    """
    if isinstance(expr, sp.MatrixBase):
        out = np.empty(expr.shape, dtype=object)
        for i in range(expr.rows):
            for j in range(expr.cols):
                out[i, j] = length_degree(expr[i, j])
        return out
    if not isinstance(expr, sp.Basic):
        raise TypeError(f"expr must be a sympy expression or matrix, got "
                        f"{type(expr).__name__}")
    expr = sp.sympify(expr)
    if expr == 0:
        return None
    S = symbols()
    lam = sp.Symbol("lambda", positive=True)
    sub = {v: lam * v for v in (S.l, S.h, S.la, S.ha, S.deq, S.px, S.py)}
    sub[S.I] = lam ** 2 * S.I
    ratio = sp.simplify(expr.xreplace(sub) / expr)
    if ratio.free_symbols - {lam}:
        return None
    n = sp.simplify(lam * sp.diff(ratio, lam) / ratio)
    if n.free_symbols or not n.is_integer:
        return None
    return int(n)


# ----------------------------------------------------------------------
# Numbers
# ----------------------------------------------------------------------
_PER_STRUT = ("k1", "k2", "k3", "c1", "c2", "c3")


def parameters(**overrides) -> dict:
    """Numeric values of the symbols, chapter-1 values by default.

    Parameters
    ----------
    **overrides : float
        Any key of :data:`decoupling.plants.GRAVIMETER_PARAMETERS`
        (``l, h, la, ha, m, I, k, c, deq``), and ``k1, k2, k3, c1, c2, c3``
        (per strut; default ``k`` and ``c``).

    Returns
    -------
    dict
        ``{sympy.Symbol: float}``.

    Raises
    ------
    TypeError
        For an unknown name or a non-numeric value.
    ValueError
        For a non-finite or out-of-range value.
    """
    from .plants import gravimeter_parameters

    per = {key: overrides.pop(key) for key in _PER_STRUT if key in overrides}
    p = gravimeter_parameters(**overrides)
    for key in ("k1", "k2", "k3"):
        p[key] = as_positive(per.get(key, p["k"]), key)
    for key in ("c1", "c2", "c3"):
        p[key] = as_nonnegative(per.get(key, p["c"]), key)
    S = symbols()
    names = ("l", "h", "la", "ha", "deq", "m", "I", "k", "c") + _PER_STRUT
    return {getattr(S, n): float(p[n]) for n in names}


def evaluate(expr, **params):
    """Substitute numbers into a symbolic result.

    Parameters
    ----------
    expr : sympy.Expr or sympy.Matrix
        Must not depend on other symbols than the model parameters (the
        Laplace variable ``s`` and the coordinates must be gone).
    **params : float
        See :func:`parameters`.

    Returns
    -------
    float or ndarray of float, shape of the matrix

    Raises
    ------
    TypeError
        If ``expr`` is not a sympy object; for bad parameters (see
        :func:`parameters`).
    ValueError
        If symbols other than the parameters remain, or the value is not
        real and finite.
    """
    if not isinstance(expr, (sp.Basic, sp.MatrixBase)):
        raise TypeError(f"expr must be a sympy expression or matrix, got "
                        f"{type(expr).__name__}")
    values = parameters(**params)
    out = expr.xreplace({k: sp.Float(v, 17) for k, v in values.items()})
    left = out.free_symbols
    if left:
        raise ValueError(f"expr depends on symbols without a value: "
                         f"{sorted(map(str, left))}")
    try:
        arr = np.array(sp.N(out, 17).tolist() if isinstance(out, sp.MatrixBase)
                       else sp.N(out, 17), dtype=float)
    except TypeError:
        raise ValueError("expr does not evaluate to real numbers") from None
    if not np.all(np.isfinite(arr)):
        raise ValueError("expr does not evaluate to finite numbers")
    return float(arr) if arr.ndim == 0 else arr


def frequency_response(omega, frame="M", **params):
    """Frequency response of the generalised forces to accelerations.

    ``G_F(jw) = -w^2 (K_F + j w C_F - w^2 M_F)^{-1}``: in ``"L"`` from the
    actuator forces ``tau`` to the strut elongation accelerations (the
    report's ``Gt``); in ``"M"`` from ``F_{M}`` to ``Xdd_{M}`` (``Gm``);
    in ``"K"`` from ``F_{K}`` to ``Xdd_{K}`` (``Gk``).

    Parameters
    ----------
    omega : array_like, shape (N,)
        Angular frequencies [rad/s], >= 0.
    frame : {"M", "K", "L"} or tuple (px, py)
    **params : float
        See :func:`parameters`; per-strut values switch to the
        ``k1..c3`` model.

    Returns
    -------
    ndarray, complex, shape (N, 3, 3)
        [m/s^2/N, rad/s^2/N, m/s^2/(N m), rad/s^2/(N m)] by block for point
        frames, [m/s^2/N] for ``"L"``.

    Raises
    ------
    TypeError
        If ``omega`` is complex or not numeric, the frame is neither a name
        nor a pair, or a parameter is unknown or not numeric (see
        :func:`parameters`).
    ValueError
        If ``omega`` is empty, not 1-D, negative or not finite, for an
        unknown frame name or a point with symbols (see :func:`evaluate`),
        for a bad parameter value, or if ``omega`` hits a pole of the
        undamped model (``c = 0``: ``K - w^2 M`` singular).
    """
    w = as_frequencies(omega)
    equal = not any(k in params for k in _PER_STRUT)
    M, C, K = (evaluate(A, **params) for A in matrices(frame, equal))
    Z = K[None] + 1j * w[:, None, None] * C[None] - (w ** 2)[:, None, None] * M[None]
    try:
        Zinv = np.linalg.inv(Z)
    except np.linalg.LinAlgError:
        raise ValueError("omega hits a pole of the model: K + j w C - w^2 M "
                         "is singular at one of the frequencies") from None
    return -(w ** 2)[:, None, None] * Zinv


def plant_frequency_response(omega, **params):
    """The chapter-1 plant, from the symbolic model: ``tau -> [Ax1..Ay2]``.

    ``G(jw) = P G_M(jw) J_M^T`` with :func:`sensor_jacobian` ``P``.

    Parameters
    ----------
    omega : array_like, shape (N,)
        Angular frequencies [rad/s].
    **params : float
        See :func:`parameters`.

    Returns
    -------
    ndarray, complex, shape (N, 4, 3)
        Acceleration per force [m/s^2/N].

    Raises
    ------
    TypeError, ValueError
        As :func:`frequency_response` (bad ``omega`` [rad/s], a pole of the
        undamped model) and :func:`parameters` (bad parameters).
    """
    equal = not any(k in params for k in _PER_STRUT)
    GM = frequency_response(omega, "M", **params)
    P = evaluate(sensor_jacobian(), **params)
    J = evaluate(jacobian("M", equal_struts=equal), **params)
    return P[None] @ GM @ J.T[None]


def poles(**params):
    """Poles of the model: roots of ``det(M s^2 + C s + K)``.

    Parameters
    ----------
    **params : float
        See :func:`parameters`.

    Returns
    -------
    ndarray, complex, shape (6,)
        [rad/s], sorted by imaginary part.

    Raises
    ------
    TypeError
        For an unknown parameter name or a non-numeric value (see
        :func:`parameters`).
    ValueError
        For a non-finite or out-of-range value (see :func:`parameters`).
    """
    equal = not any(k in params for k in _PER_STRUT)
    coeffs = [evaluate(a, **params) for a in characteristic_polynomial(equal).all_coeffs()]
    r = np.roots(coeffs)
    return r[np.argsort(r.imag)]


def characteristic_polynomial(equal_struts: bool = True):
    """``det(M s^2 + C s + K)`` at {M}, a polynomial of degree 6 in ``s``.

    Its roots are the poles of every transfer function of the model (the
    determinant changes only by the constant factor ``det(T)^2`` from one
    set of coordinates to another).

    Parameters
    ----------
    equal_struts : bool
        Equal ``k, c`` (True) or ``k1..k3, c1..c3`` (False).

    Returns
    -------
    sympy.Poly
        In ``symbols().s``, coefficients in the parameters.

    Raises
    ------
    TypeError
        If ``equal_struts`` is not a bool.
    """
    return _characteristic_polynomial(as_bool(equal_struts, "equal_struts"))


@lru_cache(maxsize=None)
def _characteristic_polynomial(equal_struts: bool):
    s = symbols().s
    Z = sp.Matrix(dynamic_stiffness("M", equal_struts))
    return sp.Poly(sp.expand(Z.det()), s)
