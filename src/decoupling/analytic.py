"""Symbolic (sympy) derivations of the gravimeter's mass, damping and
stiffness matrices and of its transfer functions (report section 2)."""
from __future__ import annotations

__all__: list = []
