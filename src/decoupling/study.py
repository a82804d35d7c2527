"""The whole Jacobian-vs-SVD study of a plant, in one call.

Both chapters that close loops (1 and 5) and the landing page's findings
table run the same pipeline: decouple the plant with the Jacobians and with
the SVD of the real approximation at ``f_svd``, design the diagonal
controllers for a crossover ``fc``, close both loops on the plant with
ground inputs, and measure coupling and transmissibility.
:func:`compare_architectures` does it for any plant; :func:`gravimeter`
and :func:`stewart_platform` are the report's two cases.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import decouple, design, metrics, plants
from ._freqresp import freqresp
from ._lti import transform
from ._validate import as_frequencies, as_positive, as_statespace

__all__ = ["Study", "compare_architectures", "gravimeter", "stewart_platform",
           "findings"]


@dataclass(frozen=True)
class Study:
    """Result of :func:`compare_architectures` (all systems are
    :class:`control.StateSpace` with named signals).

    Attributes
    ----------
    G : actuators -> sensors plant
    Gx : Jacobian-decoupled plant (cartesian forces -> cartesian motion)
    Gsvd : SVD-decoupled plant, square
    U, S, V : SVD of the real approximation of ``G(j 2 pi f_svd)``
    K_cen, K_svd : diagonal controllers of ``Gx`` and ``Gsvd``
    T_ol, T_cen, T_svd : ground accelerations -> absolute payload
        accelerations (transmissibility): open loop, centralized (Jacobian)
        control, SVD control
    fc, f_svd, f0 : crossover, SVD and controller-pole frequencies [Hz]
    """

    name: str
    G: object
    Gx: object
    Gsvd: object
    U: np.ndarray
    S: np.ndarray
    V: np.ndarray
    K_cen: object
    K_svd: object
    T_ol: object
    T_cen: object
    T_svd: object
    fc: float
    f_svd: float
    f0: float


def compare_architectures(G, Gd, Ja, Jt, *, fc, f_svd=None, f0=0.1,
                          cartesian_inputs=None, cartesian_outputs=None,
                          n_performance=None, name="plant"):
    """Jacobian and SVD decoupling, diagonal control and closed loops.

    Parameters
    ----------
    G : control.StateSpace
        Plant from the ``m`` actuator forces to the ``p >= m`` sensors.
    Gd : control.StateSpace
        The same plant with ground-acceleration inputs first, then the
        actuators; outputs: the absolute accelerations of the payload first
        (performance), then the sensors (named as in ``G``). If the sensors
        are the performance outputs themselves (as the Stewart platform's
        inertial unit), give ``Gd`` with only those outputs.
    Ja : array_like, shape (p, n) or None
        Sensor Jacobian (``None``: the sensors measure the cartesian motion).
    Jt : array_like, shape (m, n)
        Actuator Jacobian.
    fc : float
        Crossover frequency of the diagonal controllers [Hz], > 0.
    f_svd : float, optional
        Frequency of the real approximation for the SVD [Hz]; default ``fc``.
    f0 : float
        Pole of the low-pass controllers [Hz], > 0.
    cartesian_inputs, cartesian_outputs : list of str, optional
        Names of the signals of the Jacobian plant.
    n_performance : int, optional
        Number of performance outputs of ``Gd``; default its number of ground
        inputs.

    Returns
    -------
    Study

    Raises
    ------
    TypeError, ValueError
        On non-LTI plants, non-positive frequencies or mismatched signal
        names (see :func:`decoupling.design.close_loop`).
    """
    G = as_statespace(G)
    Gd = as_statespace(Gd, "Gd")
    fc = as_positive(fc, "fc")
    f_svd = fc if f_svd is None else as_positive(f_svd, "f_svd")
    f0 = as_positive(f0, "f0")
    sensors, actuators = list(G.output_labels), list(G.input_labels)
    n_ground = Gd.ninputs - G.ninputs
    if n_ground <= 0 or list(Gd.input_labels)[n_ground:] != actuators:
        raise ValueError(f"Gd must have ground inputs then the actuators "
                         f"{actuators}, got {list(Gd.input_labels)}")
    n_perf = n_ground if n_performance is None else int(n_performance)
    perf = list(Gd.output_labels)[:n_perf]
    if list(Gd.output_labels)[-len(sensors):] != sensors or Gd.noutputs == n_perf:
        # the sensors are the performance outputs: duplicate them
        measured = [s + "_meas" for s in sensors]
        idx = [list(Gd.output_labels).index(s) for s in sensors]
        sel = np.eye(Gd.noutputs)[idx]
        Gd = transform(Gd, np.vstack([np.eye(Gd.noutputs)[:n_perf], sel]),
                       outputs=perf + measured)
        sensors_cl = measured
    else:
        sensors_cl = sensors
    Gx = decouple.jacobian_decoupled_plant(G, Ja, Jt, inputs=cartesian_inputs,
                                           outputs=cartesian_outputs)
    U, S, V = decouple.svd_decoupling(G, 2 * np.pi * f_svd)
    Gsvd = decouple.svd_decoupled_plant(G, U, V)
    wc, w0 = 2 * np.pi * fc, 2 * np.pi * f0
    K_cen = design.diagonal_controller(Gx, wc, w0)
    K_svd = design.diagonal_controller(Gsvd, wc, w0)
    T_cen = design.close_loop(Gd, design.jacobian_controller(
        K_cen, Ja, Jt, inputs=sensors_cl, outputs=actuators))
    T_svd = design.close_loop(Gd, design.svd_controller(
        K_svd, U, V, inputs=sensors_cl, outputs=actuators))
    T_ol = Gd[list(range(n_perf)), list(range(n_ground))]
    return Study(name=name, G=G, Gx=Gx, Gsvd=Gsvd, U=U, S=S, V=V,
                 K_cen=K_cen, K_svd=K_svd, T_ol=T_ol, T_cen=T_cen,
                 T_svd=T_svd, fc=fc, f_svd=f_svd, f0=f0)


def gravimeter(*, fc=10.0, f_svd=None, f0=0.1, **overrides) -> Study:
    """The report's gravimeter study (sections 1.4-1.10): crossover and SVD
    at 10 Hz, controller pole at 0.1 Hz; ``overrides`` go to
    :func:`decoupling.plants.gravimeter` (e.g. ``c=500.0``)."""
    model = plants.gravimeter_model(**overrides)
    return compare_architectures(
        model.statespace(), model.statespace(disturbances=True),
        model.J_sensors, model.J_actuators, fc=fc, f_svd=f_svd, f0=f0,
        cartesian_inputs=["Fx", "Fy", "Mz"], cartesian_outputs=["Ax", "Ay", "Arz"],
        name="gravimeter")


def stewart_platform(*, fc=80.0, f_svd=30.0, f0=0.1, **overrides) -> Study:
    """The report's Stewart-platform study (section 5): SVD at 30 Hz,
    crossover at 80 Hz, controller pole at 0.1 Hz."""
    model = plants.stewart_model(**overrides)
    G = plants.stewart_platform(**overrides)
    Gd = plants.stewart_platform(disturbances=True, **overrides)
    return compare_architectures(
        G, Gd, None, model.J_actuators, fc=fc, f_svd=f_svd, f0=f0,
        cartesian_inputs=["Fx", "Fy", "Fz", "Mx", "My", "Mz"],
        cartesian_outputs=list(G.output_labels), name="Stewart platform")


def findings(study: Study, *, band=(0.5, 2.0), f_points=(1.0, 5.0), n=200):
    """Coupling and performance figures of merit of both architectures.

    Parameters
    ----------
    study : Study
    band : (float, float)
        Band around the crossover, as multiples of ``fc``, over which the
        largest Gershgorin radius is taken.
    f_points : sequence of float
        Frequencies [Hz] at which the transmissibility reduction is given.
    n : int
        Number of frequencies in the band.

    Returns
    -------
    dict
        ``{"Jacobian": {...}, "SVD": {...}}`` with the keys
        ``"max Gershgorin radius"`` (over the band),
        ``"max Gershgorin radius at 10 fc"``, ``"RGA-number at fc"`` and, for each
        frequency ``f``, ``"T reduction at f Hz"``: the worst (largest)
        ratio ``|T_cl| / |T_ol|`` over the diagonal (direct) transmissibilities
        (below 1 means the loop isolates).
    """
    lo, hi = band
    if not (0 < lo < hi):
        raise ValueError(f"band must be (lo, hi) with 0 < lo < hi, got {band}")
    fp = as_frequencies(f_points, "f_points", allow_zero=False)
    f = study.fc * np.geomspace(lo, hi, int(n))
    w = 2 * np.pi * f
    wp = 2 * np.pi * fp
    T_ol = np.abs(np.diagonal(freqresp(study.T_ol, wp), axis1=1, axis2=2))
    out = {}
    for name, P, T in [("Jacobian", study.Gx, study.T_cen),
                       ("SVD", study.Gsvd, study.T_svd)]:
        H = freqresp(P, w)
        row = {"max Gershgorin radius": float(metrics.gershgorin_radii(H).max()),
               "max Gershgorin radius at 10 fc": float(metrics.gershgorin_radii(
                   freqresp(P, 2 * np.pi * 10 * study.fc)).max()),
               "RGA-number at fc": float(metrics.rga_number(
                   freqresp(P, 2 * np.pi * study.fc))[0])}
        T_cl = np.abs(np.diagonal(freqresp(T, wp), axis1=1, axis2=2))
        for fk, r in zip(fp, (T_cl / T_ol).max(axis=1)):
            row[f"T reduction at {fk:g} Hz"] = float(r)
        out[name] = row
    return out
