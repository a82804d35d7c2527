"""Schematics drawn from code with the models' own parameters: the
gravimeter and its struts, and the control block diagrams."""
from __future__ import annotations

__all__: list = []
