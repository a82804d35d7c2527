"""Diagonal control of MIMO plants using the SVD and the Jacobian matrix.

Modules
-------
plants      the report's gravimeter and Stewart platform, rebuilt analytically
kinematics  strut Jacobians, stiffness matrices, frames of diagonal stiffness
decouple    Jacobian and SVD decoupling, real approximation
metrics     Gershgorin radii, RGA, RGA-number (vectorised over frequency)
design      diagonal controllers and closed loops
analytic    sympy derivations of the gravimeter (report section 2)
plots       figures of the book
schematics  model drawings and control block diagrams, drawn from code
badinput    catalogue of bad inputs and the errors they get
report      the report's printed numbers beside the recomputed ones
reported    the numbers the report prints, typed once
study       the whole Jacobian-vs-SVD comparison of a plant in one call
sweep       decoupling quality of the gravimeter over actuator positions
freqresp    fast frequency responses ``(N, p, m)``
identify    frequency responses measured from time records (H1, coherence)
"""
from . import (analytic, badinput, decouple, design, identify, kinematics,
               metrics, plants, plots, report, reported, schematics, study,
               sweep)
from ._freqresp import evalfr, freqresp

__all__ = ["plants", "kinematics", "decouple", "metrics", "design", "analytic",
           "plots", "schematics", "badinput", "report", "reported", "study",
           "sweep", "freqresp", "evalfr", "identify"]
__version__ = "0.1.0"
