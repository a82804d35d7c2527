"""Diagonal control of MIMO plants using the SVD and the Jacobian matrix.

Modules
-------
plants      the report's gravimeter and Stewart platform, rebuilt analytically
kinematics  strut Jacobians, stiffness matrices, frames of diagonal stiffness
decouple    Jacobian and SVD decoupling, real approximation
metrics     Gershgorin radii, RGA, RGA-number (vectorised over frequency)
design      diagonal controllers and closed loops
plots       figures of the book
freqresp    fast frequency responses ``(N, p, m)``
"""
from . import decouple, design, kinematics, metrics, plants
from ._freqresp import evalfr, freqresp

__all__ = ["plants", "kinematics", "decouple", "metrics", "design",
           "freqresp", "evalfr"]
__version__ = "0.1.0"
