"""Kinematics of rigid bodies on struts: Jacobians and stiffness matrices.

Conventions
-----------
Planar bodies (``d = 2``) have the generalised coordinates
``[x, y, Rz]`` with ``Rz`` **counter-clockwise positive**; spatial bodies
(``d = 3``) have ``[x, y, z, Rx, Ry, Rz]`` (small rotations, right-handed).
All points are expressed in the axes of the frame in which the Jacobian is
evaluated, relative to its origin (for the plants: the centre of mass {M}).

Struts are given as rows: ``b`` of shape ``(n, d)`` holds the body-side joint
points [m], ``s`` of shape ``(n, d)`` the strut directions (normalised here),
``k`` of shape ``(n,)`` the axial stiffnesses [N/m].

The strut Jacobian maps a small motion of the body to the strut elongations,
``dL = J dX``, and its transpose maps the strut forces to the wrench on the
body, ``F = J^T tau``. Its rows are ``[s_i, b_i x s_i]`` (for planar bodies
``b x s`` is the scalar ``b_x s_y - b_y s_x``).
"""
from __future__ import annotations

import numpy as np

from ._validate import as_array

__all__ = [
    "normalise_struts",
    "cross2",
    "jacobian",
    "point_jacobian",
    "stiffness_matrix",
]


def cross2(b, s):
    """Planar cross product ``b_x s_y - b_y s_x`` row by row.

    Parameters
    ----------
    b, s : ndarray, shape (n, 2)

    Returns
    -------
    ndarray, shape (n,)
    """
    return b[..., 0] * s[..., 1] - b[..., 1] * s[..., 0]


def normalise_struts(b, s, k=None, *, names=("b", "s", "k")):
    """Check strut data and return ``(b, s_unit, k)`` as float arrays.

    Parameters
    ----------
    b : array_like, shape (n, 2) or (n, 3)
        Joint points [m].
    s : array_like, shape (n, 2) or (n, 3)
        Strut directions (any non-zero length).
    k : array_like, shape (n,), optional
        Strut stiffnesses [N/m], each > 0.

    Returns
    -------
    b : ndarray, shape (n, d)
    s : ndarray, shape (n, d)
        Unit vectors.
    k : ndarray, shape (n,) or None

    Raises
    ------
    ValueError
        If the shapes disagree, ``d`` is not 2 or 3, a direction has zero
        length, an entry is not finite, or a stiffness is not positive.
    TypeError
        If an argument is not numeric.
    """
    nb, ns, nk = names
    b = as_array(b, nb, ndim=2)
    s = as_array(s, ns, ndim=2)
    if b.shape[1] not in (2, 3):
        raise ValueError(f"{nb} must have shape (n, 2) or (n, 3), got {b.shape}")
    if s.shape != b.shape:
        raise ValueError(f"{ns} must have the same shape as {nb} {b.shape}, "
                         f"got {s.shape}")
    norms = np.linalg.norm(s, axis=1)
    scale = max(1.0, float(np.max(norms)))
    bad = np.flatnonzero(norms <= 1e-12 * scale)
    if bad.size:
        raise ValueError(f"{ns} has zero-length direction(s) for strut(s) "
                         f"{bad.tolist()} (0-based rows)")
    s = s / norms[:, None]
    if k is not None:
        k = as_array(k, nk, ndim=1)
        if k.shape[0] != b.shape[0]:
            raise ValueError(f"{nk} must have shape ({b.shape[0]},) to match "
                             f"{nb}, got {k.shape}")
        if np.any(k <= 0):
            raise ValueError(f"{nk} must be positive stiffnesses [N/m], got "
                             f"{k[k <= 0].tolist()} at strut(s) "
                             f"{np.flatnonzero(k <= 0).tolist()}")
    return b, s, k


def jacobian(b, s):
    """Strut Jacobian ``J`` with rows ``[s_i, b_i x s_i]``.

    Parameters
    ----------
    b : array_like, shape (n, 2) or (n, 3)
        Body-side joint points [m] in the evaluation frame.
    s : array_like, shape (n, 2) or (n, 3)
        Strut directions; normalised here.

    Returns
    -------
    J : ndarray, shape (n, 3) for planar or (n, 6) for spatial struts
        ``dL = J dX`` (elongations [m] from ``[x, y, Rz]`` [m, m, rad] or
        ``[x, y, z, Rx, Ry, Rz]``), and ``F = J.T @ tau``.

    Raises
    ------
    ValueError, TypeError
        See :func:`normalise_struts`.

    Examples
    --------
    >>> jacobian([[0.0, -1.0]], [[1.0, 0.0]])
    array([[1., 0., 1.]])
    """
    b, s, _ = normalise_struts(b, s)
    if b.shape[1] == 2:
        return np.column_stack([s, cross2(b, s)])
    return np.hstack([s, np.cross(b, s)])


def point_jacobian(p):
    """Jacobian of the motion of body points: ``u(p) = P(p) X``.

    Parameters
    ----------
    p : array_like, shape (n, 2) or (n, 3)
        Points of the body [m], relative to the evaluation frame's origin.

    Returns
    -------
    P : ndarray, shape (2 n, 3) or (3 n, 6)
        Rows ordered point by point, then axis (``x1, y1, x2, y2, ...``).
        Planar: ``[[1, 0, -p_y], [0, 1, p_x]]`` per point (``Rz``
        counter-clockwise); spatial: ``[I, -[p]x]`` per point.

    Raises
    ------
    ValueError, TypeError
        If ``p`` is not a finite ``(n, 2)`` or ``(n, 3)`` array.
    """
    p = as_array(p, "p", ndim=2)
    d = p.shape[1]
    if d == 2:
        rows = []
        for px, py in p:
            rows += [[1.0, 0.0, -py], [0.0, 1.0, px]]
        return np.array(rows)
    if d == 3:
        blocks = []
        for px, py, pz in p:
            skew = np.array([[0.0, -pz, py], [pz, 0.0, -px], [-py, px, 0.0]])
            blocks.append(np.hstack([np.eye(3), -skew]))
        return np.vstack(blocks)
    raise ValueError(f"p must have shape (n, 2) or (n, 3), got {p.shape}")


def stiffness_matrix(b, s, k):
    """Stiffness matrix ``K = J^T diag(k) J`` of struts acting on a body.

    Parameters
    ----------
    b : array_like, shape (n, 2) or (n, 3)
        Joint points [m] in the evaluation frame.
    s : array_like, shape (n, 2) or (n, 3)
        Strut directions.
    k : array_like, shape (n,)
        Axial stiffnesses [N/m].

    Returns
    -------
    K : ndarray, shape (3, 3) or (6, 6)
        Units N/m, N/rad and N m/rad by block.

    Raises
    ------
    ValueError, TypeError
        See :func:`normalise_struts`.
    """
    b, s, k = normalise_struts(b, s, k)
    J = jacobian(b, s)
    return J.T @ (k[:, None] * J)
