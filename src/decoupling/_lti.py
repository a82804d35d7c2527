"""Small state-space utilities that keep python-control's signal names."""
from __future__ import annotations

import numpy as np

__all__ = ["transform", "names"]


def names(G):
    """Return ``(input_labels, output_labels)`` of a python-control system."""
    return list(G.input_labels), list(G.output_labels)


def transform(G, Tout=None, Tin=None, *, inputs=None, outputs=None, name=None):
    """Return the system ``Tout @ G @ Tin`` for constant matrices.

    Parameters
    ----------
    G : control.StateSpace
        System with ``p`` outputs and ``m`` inputs.
    Tout : ndarray, shape (q, p), optional
        Output transformation (identity if omitted).
    Tin : ndarray, shape (m, r), optional
        Input transformation (identity if omitted).
    inputs, outputs : list of str, optional
        Names of the new signals; default names are kept when the
        corresponding transformation is omitted.

    Returns
    -------
    control.StateSpace
        Same states as ``G``.
    """
    import control as ct

    A, B, C, D = G.A, G.B, G.C, G.D
    if Tin is not None:
        Tin = np.asarray(Tin, float)
        if Tin.ndim != 2 or Tin.shape[0] != G.ninputs:
            raise ValueError(f"Tin must have shape ({G.ninputs}, r), got {Tin.shape}")
        B, D = B @ Tin, D @ Tin
    if Tout is not None:
        Tout = np.asarray(Tout, float)
        if Tout.ndim != 2 or Tout.shape[1] != G.noutputs:
            raise ValueError(f"Tout must have shape (q, {G.noutputs}), got {Tout.shape}")
        C, D = Tout @ C, Tout @ D
    if inputs is None:
        inputs = list(G.input_labels) if Tin is None else [f"u[{i}]" for i in range(B.shape[1])]
    if outputs is None:
        outputs = list(G.output_labels) if Tout is None else [f"y[{i}]" for i in range(C.shape[0])]
    kw = {} if name is None else {"name": name}
    return ct.ss(A, B, C, D, inputs=list(inputs), outputs=list(outputs),
                 states=list(G.state_labels), **kw)
