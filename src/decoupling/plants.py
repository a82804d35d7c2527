"""Analytic rebuilds of the report's two plants on one rigid-body builder.

The Simscape models of the report cannot run here. Both plants are rebuilt
from their mechanical facts as a rigid body (planar: 3 DoF, spatial: 6 DoF)
held by spring-damper elements and driven by force actuators, with point
accelerometers. :class:`RigidBodyModel` is that builder;
:func:`gravimeter` and :func:`stewart_platform` are two instances of it.

Model
-----
Generalised coordinates ``X`` of the body's centre of mass {M}:
``[x, y, Rz]`` (planar) or ``[x, y, z, Rx, Ry, Rz]`` (spatial), small
rotations, ``Rz`` counter-clockwise positive. Every elastic element ``i``
(axial spring ``k_i``, damper ``c_i``) acts along the unit vector ``s_i`` at
the body point ``b_i``; its elongation is ``dL_i = J_i (X - W)`` where ``W``
is the rigid motion of the ground expressed at {M} and ``J_i = [s_i, b_i x
s_i]`` (for a strut the ground end ``a_i = b_i - L_i s_i`` has ``a_i x s_i =
b_i x s_i``, so body and ground share the same Jacobian row). Actuator
forces ``tau`` act along their own struts, ``F = J_a^T tau``::

    M Xdd + C (Xd - Wd) + K (X - W) = J_a^T tau,
    K = J_s^T diag(k) J_s,   C = J_s^T diag(c) J_s.

The state is ``[X - W, Xd - Wd]`` (relative motion); the ground inputs are
ground *accelerations* ``Wdd``, so every transfer is proper and the transfer
from ``Wdd`` to the absolute acceleration ``Xdd`` is the (dimensionless)
transmissibility. A sensor at body point ``p`` measures the absolute
acceleration ``P(p) Xdd`` in world axes (:func:`kinematics.point_jacobian`).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from . import kinematics
from ._validate import (as_array, as_bool, as_frequencies, as_nonnegative,
                        as_positive, as_real)

__all__ = [
    "RigidBodyModel",
    "GRAVIMETER_PARAMETERS",
    "STEWART_PARAMETERS",
    "gravimeter_parameters",
    "gravimeter_model",
    "gravimeter",
    "stewart_model",
    "stewart_platform",
    "stewart_jacobian",
]


@dataclass(frozen=True)
class RigidBodyModel:
    """A rigid body on spring-damper elements, force actuators and sensors.

    Parameters
    ----------
    mass_matrix : ndarray, shape (3, 3) or (6, 6)
        Mass matrix at the centre of mass [kg, kg m^2]; symmetric positive
        definite.
    spring_points, spring_dirs : ndarray, shape (ns, d)
        Points [m] (relative to the centre of mass, world axes) and
        directions [-] (any non-zero length, normalised here) of the
        elastic elements; ``d = 2`` or ``3``.
    stiffness : ndarray, shape (ns,)
        Axial stiffness of each element [N/m], > 0.
    damping : ndarray, shape (ns,)
        Axial viscous damping of each element [N/(m/s)], >= 0.
    actuator_points, actuator_dirs : ndarray, shape (na, d)
        Points [m] and directions [-] of the force actuators; a positive
        force pushes the body along ``+s``.
    sensor_points : ndarray, shape (nsens, d)
        Accelerometer locations [m]. Each measures all ``d`` translation
        axes (and the angular accelerations if ``sensor_angular``).
    input_names : tuple of str, length na
    output_names : tuple of str
        Length ``nsens * d``, or ``nsens * ndof`` with ``sensor_angular``.
    dof_names : tuple of str
        Names of the absolute acceleration outputs of the centre of mass
        (disturbance plant only).
    ground_names : tuple of str
        Names of the ground acceleration inputs (disturbance plant only).
    name : str
        Name of the state-space systems.
    sensor_angular : bool
        The sensors also measure the angular accelerations [rad/s^2]
        (a 6-axis inertial unit).

    Raises
    ------
    ValueError
        On inconsistent shapes (``mass_matrix`` not ``(3, 3)`` or
        ``(6, 6)``, points with the wrong number of columns, a name tuple of
        the wrong length), non-finite values, a mass matrix that is not
        symmetric positive definite, a zero-length direction, non-positive
        stiffness or negative damping (see
        :func:`decoupling.kinematics.normalise_struts`).
    TypeError
        If an array is not real and numeric, a name field is not a
        sequence, ``name`` is not a string or ``sensor_angular`` not a bool.
    """

    mass_matrix: np.ndarray
    spring_points: np.ndarray
    spring_dirs: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    actuator_points: np.ndarray
    actuator_dirs: np.ndarray
    sensor_points: np.ndarray
    input_names: tuple
    output_names: tuple
    dof_names: tuple
    ground_names: tuple
    name: str = "plant"
    sensor_angular: bool = False
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self):
        M = as_array(self.mass_matrix, "mass_matrix", ndim=2)
        n = M.shape[0]
        if M.shape not in ((3, 3), (6, 6)):
            raise ValueError(f"mass_matrix must be (3, 3) or (6, 6), got {M.shape}")
        if not np.allclose(M, M.T, rtol=1e-12, atol=0):
            raise ValueError("mass_matrix must be symmetric")
        if np.min(np.linalg.eigvalsh(M)) <= 0:
            raise ValueError("mass_matrix must be positive definite (masses and "
                             "inertias > 0)")
        d = 2 if n == 3 else 3
        b, s, k = kinematics.normalise_struts(
            self.spring_points, self.spring_dirs, self.stiffness,
            names=("spring_points", "spring_dirs", "stiffness"))
        if b.shape[1] != d:
            raise ValueError(f"spring_points must have {d} columns for a "
                             f"{n}-DoF body, got {b.shape}")
        c = as_array(self.damping, "damping", shape=(b.shape[0],))
        if np.any(c < 0):
            raise ValueError("damping must be >= 0 [N/(m/s)]")
        ba, sa, _ = kinematics.normalise_struts(
            self.actuator_points, self.actuator_dirs,
            names=("actuator_points", "actuator_dirs", "k"))
        if ba.shape[1] != d:
            raise ValueError(f"actuator_points must have {d} columns, got {ba.shape}")
        p = as_array(self.sensor_points, "sensor_points", ndim=2)
        if p.shape[1] != d:
            raise ValueError(f"sensor_points must have {d} columns, got {p.shape}")
        if len(self.input_names) != ba.shape[0]:
            raise ValueError(f"input_names must have {ba.shape[0]} names, got "
                             f"{len(self.input_names)}")
        per_sensor = n if self.sensor_angular else d
        if len(self.output_names) != p.shape[0] * per_sensor:
            raise ValueError(f"output_names must have {p.shape[0] * per_sensor} names, "
                             f"got {len(self.output_names)}")
        if len(self.dof_names) != n or len(self.ground_names) != n:
            raise ValueError(f"dof_names and ground_names must have {n} names")
        if not isinstance(self.name, str):
            raise TypeError(f"name must be a str, got {type(self.name).__name__}")
        as_bool(self.sensor_angular, "sensor_angular")
        for attr, val in [("mass_matrix", M), ("spring_points", b),
                          ("spring_dirs", s), ("stiffness", k), ("damping", c),
                          ("actuator_points", ba), ("actuator_dirs", sa),
                          ("sensor_points", p)]:
            val.setflags(write=False)
            object.__setattr__(self, attr, val)
        for attr in ("input_names", "output_names", "dof_names", "ground_names"):
            object.__setattr__(self, attr, tuple(getattr(self, attr)))

    # --- matrices -----------------------------------------------------
    @property
    def ndof(self) -> int:
        """Number of degrees of freedom (3 or 6)."""
        return self.mass_matrix.shape[0]

    @property
    def J_springs(self) -> np.ndarray:
        """Jacobian of the elastic elements at {M}, shape (ns, ndof) [-, m]."""
        return kinematics.jacobian(self.spring_points, self.spring_dirs)

    @property
    def J_actuators(self) -> np.ndarray:
        """Actuator Jacobian at {M}, shape (na, ndof) [-, m]: ``F = J^T tau``."""
        return kinematics.jacobian(self.actuator_points, self.actuator_dirs)

    @property
    def J_sensors(self) -> np.ndarray:
        """Sensor Jacobian at {M}, shape (noutputs, ndof) [-, m]: ``a = J Xdd``."""
        P = kinematics.point_jacobian(self.sensor_points)
        if not self.sensor_angular:
            return P
        n, d = self.ndof, self.sensor_points.shape[1]
        rot = np.hstack([np.zeros((n - d, d)), np.eye(n - d)])
        return np.vstack([np.vstack([P[i * d:(i + 1) * d], rot])
                          for i in range(self.sensor_points.shape[0])])

    @property
    def K(self) -> np.ndarray:
        """Stiffness matrix at {M}, shape (ndof, ndof) [N/m, N/rad, N m/rad]."""
        Js = self.J_springs
        return Js.T @ (self.stiffness[:, None] * Js)

    @property
    def C(self) -> np.ndarray:
        """Damping matrix at {M}, shape (ndof, ndof) [N/(m/s), N m/(rad/s)]."""
        Js = self.J_springs
        return Js.T @ (self.damping[:, None] * Js)

    @property
    def M(self) -> np.ndarray:
        """Mass matrix at {M}, shape (ndof, ndof) [kg, kg m^2]."""
        return self.mass_matrix

    def with_(self, **changes) -> "RigidBodyModel":
        """Return a copy with some fields replaced (e.g. ``damping``).

        Parameters
        ----------
        **changes
            New values of fields of :class:`RigidBodyModel`.

        Returns
        -------
        RigidBodyModel

        Raises
        ------
        TypeError
            For an unknown field name; for bad values, as the constructor.
        ValueError
            For bad values, as the constructor (:class:`RigidBodyModel`).
        """
        return replace(self, **changes)

    # --- dynamics -----------------------------------------------------
    def statespace(self, disturbances: bool = False):
        """The plant as a :class:`control.StateSpace` with named signals.

        Parameters
        ----------
        disturbances : bool
            If False: inputs are the actuator forces [N], outputs the sensor
            accelerations [m/s^2]. If True: inputs are the ground
            accelerations (``ground_names``) then the actuator forces;
            outputs are the absolute accelerations of the centre of mass
            (``dof_names``) then the sensors.

        Returns
        -------
        control.StateSpace
            ``2 * ndof`` states ``[X - W, Xd - Wd]``.

        Raises
        ------
        TypeError
            If ``disturbances`` is not a bool.
        """
        import control as ct

        disturbances = as_bool(disturbances, "disturbances")
        n = self.ndof
        Minv = np.linalg.inv(self.M)
        A = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-Minv @ self.K, -Minv @ self.C]])
        Bt = np.vstack([np.zeros((n, len(self.input_names))),
                        Minv @ self.J_actuators.T])
        Cacc = np.hstack([-Minv @ self.K, -Minv @ self.C])   # absolute Xdd
        Dacc = Minv @ self.J_actuators.T
        P = self.J_sensors
        states = [f"r{q}" for q in self.dof_names] + \
                 [f"v{q}" for q in self.dof_names]
        if not disturbances:
            return ct.ss(A, Bt, P @ Cacc, P @ Dacc, inputs=list(self.input_names),
                         outputs=list(self.output_names), states=states,
                         name=self.name)
        Bw = np.vstack([np.zeros((n, n)), -np.eye(n)])
        B = np.hstack([Bw, Bt])
        Cout = np.vstack([Cacc, P @ Cacc])
        Dout = np.vstack([np.hstack([np.zeros((n, n)), Dacc]),
                          np.hstack([np.zeros((P.shape[0], n)), P @ Dacc])])
        return ct.ss(A, B, Cout, Dout,
                     inputs=list(self.ground_names) + list(self.input_names),
                     outputs=list(self.dof_names) + list(self.output_names),
                     states=states, name=self.name + "_d")

    def frequency_response(self, omega) -> np.ndarray:
        """Actuator-to-sensor response from the second-order form.

        ``G(jw) = -w^2 P (K + j w C - w^2 M)^{-1} J_a^T``, evaluated as one
        batched solve; much cheaper than building a state-space model, for
        parameter sweeps.

        Parameters
        ----------
        omega : array_like, shape (N,)
            Angular frequencies [rad/s], >= 0.

        Returns
        -------
        ndarray, complex, shape (N, nsens*d, na)
            Acceleration per force [m/s^2/N, rad/s^2/N].

        Raises
        ------
        TypeError
            If ``omega`` is complex (pass real frequencies in rad/s, Hz
            times ``2 pi``) or not numeric.
        ValueError
            If ``omega`` is empty, negative, not finite, or a frequency is a
            natural frequency of the undamped plant (``K - w^2 M``
            singular).
        """
        w = as_frequencies(omega)
        # below 1 rad/s: -w^2 (K + jwC - w^2 M)^-1; above: the same divided
        # through by -w^2, (M - jC/w - K/w^2)^-1, which neither overflows at
        # huge w nor loses the D-term limit P M^-1 Ja^T
        lo = w < 1.0
        wl, wh = w[lo][:, None, None], w[~lo][:, None, None]
        Z = np.empty((w.size,) + self.M.shape, dtype=complex)
        Z[lo] = self.K[None] + 1j * wl * self.C[None] - wl ** 2 * self.M[None]
        Z[~lo] = self.M[None] - 1j * self.C[None] / wh - self.K[None] / wh / wh
        try:
            X = np.linalg.solve(Z, np.broadcast_to(
                self.J_actuators.T, (w.size,) + self.J_actuators.T.shape))
        except np.linalg.LinAlgError:
            raise ValueError("omega hits a pole of the plant: K + j w C - w^2 "
                             "M is singular at one of the frequencies") from None
        H = self.J_sensors[None] @ X
        H[lo] *= -(w[lo] ** 2)[:, None, None]
        return H


# ----------------------------------------------------------------------
# Gravimeter (report section 1)
# ----------------------------------------------------------------------
#: Parameters of the gravimeter (report section 1.2). Lengths [m], mass
#: [kg], inertia [kg m^2], stiffness [N/m], damping [N/(m/s)], gravity [m/s^2].
GRAVIMETER_PARAMETERS = {
    "l": 1.0,     # length of the mass
    "h": 1.7,     # height of the mass
    "la": 0.5,    # horizontal position of the vertical struts (l/2)
    "ha": 0.85,   # vertical position of the horizontal strut (h/2)
    "m": 400.0,   # mass
    "I": 115.0,   # inertia about the centre of mass
    "k": 15e3,    # strut stiffness
    "c": 20.0,    # strut damping
    "deq": 0.2,   # strut rest length (no effect on the linear dynamics)
    "g": 0.0,     # gravity (the report sets it to 0; no preload)
}


def gravimeter_parameters(**overrides) -> dict:
    """Return the gravimeter parameters with some of them replaced.

    Parameters
    ----------
    **overrides : float
        Any key of :data:`GRAVIMETER_PARAMETERS`, e.g. ``c=500.0`` or
        ``la=0.35``.

    Returns
    -------
    dict
        Validated parameters.

    Raises
    ------
    TypeError
        For an unknown parameter name or a non-numeric value.
    ValueError
        For a non-finite value, ``l, h, m, I, k, deq <= 0``, ``c < 0`` or
        ``g != 0`` (gravity and preload are not modelled, as in the report).
    """
    unknown = sorted(set(overrides) - set(GRAVIMETER_PARAMETERS))
    if unknown:
        raise TypeError(f"unknown gravimeter parameter(s) {unknown}; known: "
                        f"{sorted(GRAVIMETER_PARAMETERS)}")
    p = dict(GRAVIMETER_PARAMETERS, **overrides)
    for key in ("l", "h", "m", "I", "k", "deq"):
        p[key] = as_positive(p[key], key)
    p["c"] = as_nonnegative(p["c"], "c")
    for key in ("la", "ha", "g"):
        p[key] = as_real(p[key], key)
    if p["g"] != 0.0:
        raise ValueError("g must be 0: gravity (and the preload it needs) is "
                         "not modelled, as in the report")
    return p


def gravimeter_model(**overrides) -> RigidBodyModel:
    """The gravimeter as a :class:`RigidBodyModel` (see :func:`gravimeter`).

    Parameters
    ----------
    **overrides : float
        Any key of :data:`GRAVIMETER_PARAMETERS` (lengths [m], ``m`` [kg],
        ``I`` [kg m^2], ``k`` [N/m], ``c`` [N/(m/s)]), e.g. ``la=0.35``.

    Returns
    -------
    RigidBodyModel
        3 DoF, three struts (springs and actuators at the same points), two
        2-axis accelerometers.

    Raises
    ------
    TypeError, ValueError
        See :func:`gravimeter_parameters` (the only checks: the model built
        from valid parameters is always valid).
    """
    p = gravimeter_parameters(**overrides)
    l, h, la, ha = p["l"], p["h"], p["la"], p["ha"]
    b = np.array([[-l / 2, -ha], [-la, -h / 2], [la, -h / 2]])
    s = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])
    return RigidBodyModel(
        mass_matrix=np.diag([p["m"], p["m"], p["I"]]),
        spring_points=b, spring_dirs=s,
        stiffness=np.full(3, p["k"]), damping=np.full(3, p["c"]),
        actuator_points=b, actuator_dirs=s,
        sensor_points=np.array([[-l / 2, -h / 2], [0.0, h / 2]]),
        input_names=("F1", "F2", "F3"),
        output_names=("Ax1", "Ay1", "Ax2", "Ay2"),
        dof_names=("Ax", "Ay", "Arz"),
        ground_names=("Dx", "Dy", "Rz"),
        name="gravimeter",
    )


def gravimeter(disturbances: bool = False, **overrides):
    """The report's gravimeter (section 1) as a state-space plant.

    A brick ``l x h`` of mass ``m`` and inertia ``I`` on three struts
    (spring ``k``, damper ``c`` and force actuator in parallel): strut 1
    horizontal at height ``-ha``, struts 2 and 3 vertical at ``x = -la`` and
    ``+la``. Accelerometer 1 at the bottom-left corner ``(-l/2, -h/2)``,
    accelerometer 2 at the top centre ``(0, h/2)``; both measure absolute
    acceleration in world axes.

    Parameters
    ----------
    disturbances : bool
        False: inputs ``F1 F2 F3`` [N], outputs ``Ax1 Ay1 Ax2 Ay2`` [m/s^2].
        True: inputs ``Dx Dy Rz`` (ground accelerations [m/s^2, rad/s^2])
        then ``F1 F2 F3``; outputs ``Ax Ay Arz`` (absolute acceleration of
        the centre of mass) then ``Ax1 Ay1 Ax2 Ay2``.
    **overrides : float
        Any parameter of :data:`GRAVIMETER_PARAMETERS`, e.g. ``c=500.0``.

    Returns
    -------
    control.StateSpace
        6 states.

    Raises
    ------
    TypeError
        If ``disturbances`` is not a bool; for an unknown parameter name or
        a non-numeric value (see :func:`gravimeter_parameters`).
    ValueError
        For a bad parameter value (see :func:`gravimeter_parameters`).

    Examples
    --------
    >>> G = gravimeter()
    >>> G.ninputs, G.noutputs, G.nstates
    (3, 4, 6)
    """
    disturbances = as_bool(disturbances, "disturbances")
    return gravimeter_model(**overrides).statespace(disturbances=disturbances)


# ----------------------------------------------------------------------
# Drone Stewart platform (report section 5)
# ----------------------------------------------------------------------
#: Parameters of the drone Stewart platform (report section 5.1). Positions
#: [m] relative to the top platform's centre of mass, world axes.
STEWART_PARAMETERS = {
    "m": 0.2,                                   # top platform mass [kg]
    "inertia": (6.6806e-5, 6.6805e-5, 1.30570e-4),  # [kg m^2]
    "a": np.array([                             # bottom joints a_i
        [-0.0079910952, -0.0308114774, -0.0151012925],
        [0.0306789993, -0.0084852879, -0.0151012925],
        [0.0306789993, 0.0084852749, -0.0151012925],
        [-0.0079910952, 0.0308114644, -0.0151012925],
        [-0.0226880337, 0.022326183, -0.0151012925],
        [-0.0226880337, -0.022326196, -0.0151012925]]),
    "b": np.array([                             # top joints b_i
        [0.0095155113, -0.0308114773, -0.0024925693],
        [0.0219256958, -0.0236464542, -0.0024925699],
        [0.021925696, 0.0236464408, -0.0024925693],
        [0.0095155113, 0.0308114645, -0.0024925693],
        [-0.0314413372, 0.0071650167, -0.0024925699],
        [-0.0314413371, -0.0071650296, -0.0024925699]]),
    "kx": 500.0 / 3, "ky": 500.0 / 3, "kz": 1000.0 / 3,   # [N/m]
    "cx": 0.025, "cy": 0.025, "cz": 0.025,               # [N/(m/s)]
    "spring_radius": 0.035,                              # [m]
    "spring_angles_deg": (60.0, -60.0, 180.0),
    "spring_top_z": -5.872e-3,                           # [m]
    "spring_bottom_z": -21.029e-3,                       # [m]
}


def stewart_model(**overrides) -> RigidBodyModel:
    """The drone Stewart platform as a :class:`RigidBodyModel`.

    The suspension is three 3-axis springs (rotations free): each is three
    axial elements along the world axes at its top point, with ``kx, ky,
    kz`` and ``cx, cy, cz``. The six actuators are pure forces along the
    legs ``s_i = (b_i - a_i)/|b_i - a_i|``.

    Parameters
    ----------
    **overrides
        Any key of :data:`STEWART_PARAMETERS`: ``m`` [kg], ``inertia``
        [kg m^2], joints ``a``, ``b`` [m], ``kx, ky, kz`` [N/m], ``cx, cy,
        cz`` [N/(m/s)], ``spring_radius``, ``spring_top_z``,
        ``spring_bottom_z`` [m], ``spring_angles_deg`` [deg].

    Returns
    -------
    RigidBodyModel
        6 DoF, six legs, one 6-axis inertial unit at the centre of mass.

    Raises
    ------
    TypeError
        For an unknown parameter name or a non-numeric value.
    ValueError
        For bad values: ``m``, ``inertia``, ``spring_radius``, ``kx, ky,
        kz`` not positive, ``cx, cy, cz`` negative, ``a``/``b`` not
        ``(6, 3)``, a leg of zero length (``a_i = b_i``), non-finite
        entries (see also :class:`RigidBodyModel`).
    """
    unknown = sorted(set(overrides) - set(STEWART_PARAMETERS))
    if unknown:
        raise TypeError(f"unknown Stewart platform parameter(s) {unknown}; "
                        f"known: {sorted(STEWART_PARAMETERS)}")
    p = dict(STEWART_PARAMETERS, **overrides)
    m = as_positive(p["m"], "m")
    inertia = as_array(p["inertia"], "inertia", shape=(3,))
    if np.any(inertia <= 0):
        raise ValueError("inertia must be positive [kg m^2]")
    a = as_array(p["a"], "a", shape=(6, 3))
    b = as_array(p["b"], "b", shape=(6, 3))
    leg = np.linalg.norm(b - a, axis=1)
    short = np.flatnonzero(leg <= 1e-9 * max(float(np.abs(b).max()), 1e-3))
    if short.size:
        raise ValueError(f"legs {short.tolist()} (0-based) have zero length: "
                         "a_i = b_i, the strut has no direction")
    ang = np.deg2rad(as_array(p["spring_angles_deg"], "spring_angles_deg",
                              ndim=1))
    r = as_positive(p["spring_radius"], "spring_radius")
    for key in ("spring_top_z", "spring_bottom_z"):
        p[key] = as_real(p[key], key, unit="m")
    top = np.column_stack([r * np.cos(ang), r * np.sin(ang),
                           np.full(ang.size, float(p["spring_top_z"]))])
    pts = np.repeat(top, 3, axis=0)
    dirs = np.tile(np.eye(3), (ang.size, 1))
    kxyz = np.array([as_positive(p[key], key) for key in ("kx", "ky", "kz")])
    cxyz = np.array([as_nonnegative(p[key], key) for key in ("cx", "cy", "cz")])
    return RigidBodyModel(
        mass_matrix=np.diag([m, m, m, *inertia]),
        spring_points=pts, spring_dirs=dirs,
        stiffness=np.tile(kxyz, ang.size), damping=np.tile(cxyz, ang.size),
        actuator_points=b, actuator_dirs=b - a,
        sensor_points=np.zeros((1, 3)),
        input_names=tuple(f"F{i}" for i in range(1, 7)),
        output_names=("Ax", "Ay", "Az", "Arx", "Ary", "Arz"),
        dof_names=("Ax", "Ay", "Az", "Arx", "Ary", "Arz"),
        ground_names=("Dwx", "Dwy", "Dwz", "Rwx", "Rwy", "Rwz"),
        name="stewart",
        sensor_angular=True,
    )


def stewart_platform(disturbances: bool = False, **overrides):
    """The report's drone Stewart platform (section 5) as a state-space plant.

    Parameters
    ----------
    disturbances : bool
        False: inputs ``F1..F6`` [N], outputs ``Ax Ay Az Arx Ary Arz``
        (6-axis inertial unit at the top's centre of mass [m/s^2, rad/s^2]).
        True: inputs ``Dwx Dwy Dwz Rwx Rwy Rwz`` (ground accelerations,
        rotations about the top's centre of mass) then ``F1..F6``.
        The sensor is at the centre of mass, so the outputs are the same.
    **overrides
        See :func:`stewart_model`.

    Returns
    -------
    control.StateSpace
        12 states (the report's Simscape linearisation has 24: it adds the
        states of the input filters of the motion-driven bottom platform).

    Raises
    ------
    TypeError, ValueError
        See :func:`stewart_model`; ``TypeError`` also if ``disturbances`` is
        not a bool.
    """
    disturbances = as_bool(disturbances, "disturbances")
    G = stewart_model(**overrides).statespace(disturbances=disturbances)
    if disturbances:
        # sensor outputs duplicate the centre-of-mass outputs: keep one set
        G = G[list(range(6)), :]
        G.output_labels = ["Ax", "Ay", "Az", "Arx", "Ary", "Arz"]
    return G


def stewart_jacobian(**overrides) -> np.ndarray:
    """Jacobian of the Stewart platform's legs at the top's centre of mass.

    Parameters
    ----------
    **overrides
        See :func:`stewart_model`.

    Returns
    -------
    ndarray, shape (6, 6)
        Rows are legs, ``[s_i, b_i x s_i]`` [-, m]; ``F = J^T tau``.

    Raises
    ------
    TypeError, ValueError
        See :func:`stewart_model`.
    """
    return stewart_model(**overrides).J_actuators


# ----------------------------------------------------------------------
# Second-order models and the later version's test model
# ----------------------------------------------------------------------
__all__ += ["MechanicalModel", "TEST_MODEL_PARAMETERS", "test_model"]


def _symmetric(A, name):
    """Raise ValueError if the square matrix ``A`` is not symmetric."""
    scale = float(np.max(np.abs(A)))
    if np.max(np.abs(A - A.T)) > 1e-10 * scale:
        raise ValueError(f"{name} must be symmetric, got max |{name} - "
                         f"{name}^T| = {np.max(np.abs(A - A.T)):.3g} "
                         f"(max |{name}| = {scale:.3g})")


def _names(names, n, field_name):
    if isinstance(names, (str, bytes)) or not hasattr(names, "__len__"):
        raise TypeError(f"{field_name} must be a sequence of {n} names, got "
                        f"{type(names).__name__}")
    names = tuple(names)
    if not all(isinstance(v, str) for v in names):
        raise TypeError(f"{field_name} must hold strings")
    if len(names) != n:
        raise ValueError(f"{field_name} must have {n} names, got {len(names)}")
    if len(set(names)) != n:
        raise ValueError(f"{field_name} must be unique, got {list(names)}")
    return names


@dataclass(frozen=True)
class MechanicalModel:
    """A linear mechanical system in second-order form, with ground motion.

    ``M q'' + C (q' - E w') + K (q - E w) = Bq u`` with sensors
    ``y = Cq (q - E w)`` (``derivative=0``, e.g. strut elongations),
    ``y = Cq (q' - E w')`` (``derivative=1``) or ``y = Cq q''``
    (``derivative=2``, accelerometers: absolute). ``w`` is the rigid motion
    of the ground and ``E`` lifts it to the generalised coordinates (the
    motion ``q = E w`` deforms no elastic element).

    Parameters
    ----------
    M : ndarray, shape (n, n)
        Mass matrix [kg, kg m^2]; symmetric positive definite.
    K : ndarray, shape (n, n)
        Stiffness matrix [N/m, N m/rad]; symmetric.
    C : ndarray, shape (n, n)
        Damping matrix [N/(m/s), N m/(rad/s)].
    Bq : ndarray, shape (n, m)
        Input matrix: generalised forces of the ``m`` actuators [-, m].
    Cq : ndarray, shape (p, n)
        Output matrix of the ``p`` sensors [-, m].
    derivative : int
        Which derivative of the coordinates the sensors measure: 0, 1 or 2.
    ground : ndarray, shape (n, nw)
        ``E``: coordinates moved by a unit rigid ground motion [-, m].
    performance : tuple of int
        Indices of the coordinates whose absolute accelerations are the
        performance outputs of the disturbance plant.
    input_names : tuple of str, length m
    output_names : tuple of str, length p
    dof_names : tuple of str, length n
        Names of the coordinates (used for the state names).
    ground_names : tuple of str, length nw
        Names of the ground-acceleration inputs.
    performance_names : tuple of str
        Names of the performance outputs, one per entry of ``performance``.
    name : str
        Name of the state-space systems.

    Raises
    ------
    ValueError
        If a matrix has the wrong shape or NaN/inf, ``M`` is not symmetric
        positive definite, ``K`` is not symmetric, ``derivative`` is not 0,
        1 or 2, a performance index is out of range, or a name tuple has
        the wrong length or repeated names.
    TypeError
        If a matrix is not real and numeric, ``derivative`` or a
        performance index is not an integer, or a name is not a string.
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    Bq: np.ndarray
    Cq: np.ndarray
    derivative: int
    ground: np.ndarray
    performance: tuple
    input_names: tuple
    output_names: tuple
    dof_names: tuple
    ground_names: tuple
    performance_names: tuple
    name: str = "plant"

    def __post_init__(self):
        from ._validate import as_int

        M = as_array(self.M, "M", ndim=2)
        n = M.shape[0]
        if M.shape != (n, n):
            raise ValueError(f"M must be square, got shape {M.shape}")
        _symmetric(M, "M")
        if np.min(np.linalg.eigvalsh((M + M.T) / 2)) <= 0:
            raise ValueError("M must be positive definite (every mass and "
                             "inertia > 0)")
        K = as_array(self.K, "K", shape=(n, n))
        _symmetric(K, "K")
        C = as_array(self.C, "C", shape=(n, n))
        Bq = as_array(self.Bq, "Bq", ndim=2)
        if Bq.shape[0] != n:
            raise ValueError(f"Bq must have {n} rows (one per coordinate), "
                             f"got shape {Bq.shape}")
        Cq = as_array(self.Cq, "Cq", ndim=2)
        if Cq.shape[1] != n:
            raise ValueError(f"Cq must have {n} columns (one per coordinate), "
                             f"got shape {Cq.shape}")
        r = as_int(self.derivative, "derivative")
        if r not in (0, 1, 2):
            raise ValueError(f"derivative must be 0, 1 or 2, got {r}")
        E = as_array(self.ground, "ground", ndim=2)
        if E.shape[0] != n:
            raise ValueError(f"ground must have {n} rows, got shape {E.shape}")
        perf = tuple(as_int(i, "performance") for i in self.performance)
        if not perf or any(i < 0 or i >= n for i in perf):
            raise ValueError(f"performance must hold indices in [0, {n}), got "
                             f"{list(perf)}")
        if not isinstance(self.name, str):
            raise TypeError(f"name must be a str, got {type(self.name).__name__}")
        names = {
            "input_names": _names(self.input_names, Bq.shape[1], "input_names"),
            "output_names": _names(self.output_names, Cq.shape[0], "output_names"),
            "dof_names": _names(self.dof_names, n, "dof_names"),
            "ground_names": _names(self.ground_names, E.shape[1], "ground_names"),
            "performance_names": _names(self.performance_names, len(perf),
                                        "performance_names"),
        }
        for attr, val in [("M", M), ("K", K), ("C", C), ("Bq", Bq),
                          ("Cq", Cq), ("ground", E)]:
            val.setflags(write=False)
            object.__setattr__(self, attr, val)
        object.__setattr__(self, "derivative", r)
        object.__setattr__(self, "performance", perf)
        for attr, val in names.items():
            object.__setattr__(self, attr, val)

    @property
    def ndof(self) -> int:
        """Number of generalised coordinates ``n``."""
        return self.M.shape[0]

    @classmethod
    def from_rigid_body(cls, model: RigidBodyModel) -> "MechanicalModel":
        """The same plant as a :class:`RigidBodyModel`, in second-order form.

        ``Bq = J_actuators^T``, ``Cq = J_sensors``, accelerometers
        (``derivative=2``), ``E = I`` and every coordinate a performance
        output (named ``model.dof_names``).

        Parameters
        ----------
        model : RigidBodyModel

        Returns
        -------
        MechanicalModel

        Raises
        ------
        TypeError
            If ``model`` is not a :class:`RigidBodyModel`.
        """
        if not isinstance(model, RigidBodyModel):
            raise TypeError(f"model must be a RigidBodyModel, got "
                            f"{type(model).__name__}")
        n = model.ndof
        return cls(M=model.M, K=model.K, C=model.C, Bq=model.J_actuators.T,
                   Cq=model.J_sensors, derivative=2, ground=np.eye(n),
                   performance=tuple(range(n)), input_names=model.input_names,
                   output_names=model.output_names,
                   dof_names=model.dof_names,
                   ground_names=model.ground_names,
                   performance_names=model.dof_names, name=model.name)

    def with_(self, **changes) -> "MechanicalModel":
        """Return a copy with some fields replaced (e.g. ``C``).

        Parameters
        ----------
        **changes
            New values of fields of :class:`MechanicalModel`.

        Returns
        -------
        MechanicalModel

        Raises
        ------
        TypeError
            For an unknown field name; for bad values, as the constructor.
        ValueError
            For bad values, as the constructor.
        """
        return replace(self, **changes)

    def statespace(self, disturbances: bool = False):
        """The plant as a :class:`control.StateSpace` with named signals.

        Parameters
        ----------
        disturbances : bool
            False: actuators ``u`` -> sensors ``y``. True: inputs the ground
            accelerations ``w''`` (``ground_names``) then the actuators;
            outputs the absolute accelerations of the ``performance``
            coordinates (``performance_names``) then the sensors (a sensor
            whose name is also a performance name gets the suffix
            ``"_meas"``).

        Returns
        -------
        control.StateSpace
            ``2 n`` states: the coordinates relative to the ground motion
            ``q - E w`` and their velocities.

        Raises
        ------
        TypeError
            If ``disturbances`` is not a bool.
        """
        import control as ct

        disturbances = as_bool(disturbances, "disturbances")
        n, m = self.ndof, self.Bq.shape[1]
        Minv = np.linalg.inv(self.M)
        A = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-Minv @ self.K, -Minv @ self.C]])
        Bu = np.vstack([np.zeros((n, m)), Minv @ self.Bq])
        Cacc = A[n:]                                  # absolute q''
        Dacc = Minv @ self.Bq
        p = self.Cq.shape[0]
        if self.derivative == 0:
            Cy, Dy = np.hstack([self.Cq, np.zeros((p, n))]), np.zeros((p, m))
        elif self.derivative == 1:
            Cy, Dy = np.hstack([np.zeros((p, n)), self.Cq]), np.zeros((p, m))
        else:
            Cy, Dy = self.Cq @ Cacc, self.Cq @ Dacc
        states = [f"r{q}" for q in self.dof_names] + \
                 [f"v{q}" for q in self.dof_names]
        if not disturbances:
            return ct.ss(A, Bu, Cy, Dy, inputs=list(self.input_names),
                         outputs=list(self.output_names), states=states,
                         name=self.name)
        nw = self.ground.shape[1]
        Bw = np.vstack([np.zeros((n, nw)), -self.ground])
        S = np.eye(n)[list(self.performance)]
        Cout = np.vstack([S @ Cacc, Cy])
        Dout = np.vstack([np.hstack([np.zeros((S.shape[0], nw)), S @ Dacc]),
                          np.hstack([np.zeros((p, nw)), Dy])])
        perf = list(self.performance_names)
        sensors = [s + "_meas" if s in perf else s for s in self.output_names]
        return ct.ss(A, np.hstack([Bw, Bu]), Cout, Dout,
                     inputs=list(self.ground_names) + list(self.input_names),
                     outputs=perf + sensors, states=states,
                     name=self.name + "_d")


#: Parameters of the later version's test model (its section "Test Model"):
#: the gravimeter's body twice as tall, three struts with collocated
#: elongation sensors. Lengths [m], masses [kg], inertia [kg m^2],
#: stiffness [N/m], damping [N/(m/s)], frequency [Hz]. ``b`` (``None``:
#: from ``l, h, la, ha``) are the struts' body points; ``mr, fr, cr,
#: spurious_point, spurious_dir`` define the optional spurious resonance.
TEST_MODEL_PARAMETERS = {
    "l": 1.0,       # width of the body
    "h": 3.4,       # height of the body
    "la": 0.5,      # horizontal position of the vertical struts (l/2)
    "ha": 1.7,      # vertical position of the horizontal strut (h/2)
    "m": 400.0,     # total mass (body, plus the spurious mass if any)
    "I": 115.0,     # inertia of the body about its centre of mass
    "k": 15e3,      # strut stiffness (scalar or one per strut)
    "c": 20.0,      # strut damping (scalar or one per strut)
    "b": None,      # strut body points, shape (3, 2)
    "mr": 5.0,      # spurious mass
    "fr": 10.0,     # spurious resonance, kr = (2 pi fr)^2 mr
    "cr": 10.0,     # damping of the spurious mass
    "spurious_point": None,         # where its spring holds the body (0, h/2)
    "spurious_dir": (1.0, 0.0),     # direction in which it moves
}


def _per_strut(val, name, positive):
    arr = as_array(val, name, ndim=(0, 1))
    arr = np.broadcast_to(arr, (3,)) if arr.ndim == 0 else arr
    if arr.shape != (3,):
        raise ValueError(f"{name} must be a scalar or have 3 entries (one per "
                         f"strut), got shape {arr.shape}")
    if (positive and np.any(arr <= 0)) or np.any(arr < 0):
        raise ValueError(f"{name} must be {'> 0' if positive else '>= 0'}, "
                         f"got {arr.tolist()}")
    return np.array(arr, dtype=float)


def test_model(spurious: bool = False, **overrides) -> MechanicalModel:
    """The later version's test model: a body on three collocated struts.

    A rigid body (``l x h``, mass ``m``, inertia ``I``) on three struts,
    each a spring ``k``, a damper ``c`` and a force actuator in parallel:
    strut 1 horizontal at ``(-l/2, -ha)``, struts 2 and 3 vertical at
    ``(-la, -h/2)`` and ``(la, -h/2)``; each strut measures its own
    elongation ``L_i`` (collocated pairs), so ``Bq = J^T``, ``Cq = J``
    (``J`` from :func:`decoupling.kinematics.jacobian`) and
    ``M = diag(m, m, I)``, ``K = J^T diag(k) J``, ``C = J^T diag(c) J``.

    With ``spurious=True`` a mass ``mr`` is taken out of the body (which
    keeps ``m - mr`` and its inertia ``I``) and held by a spring
    ``kr = (2 pi fr)^2 mr`` and a damper ``cr`` at the body point
    ``spurious_point``, free to move along ``spurious_dir``: a fourth
    coordinate, the absolute displacement of that mass along
    ``spurious_dir``. The reference gives ``mr, fr, cr`` and the body
    mass; where the mass is held is this package's choice (its drawing is
    not available): at the top of the body, ``(0, h/2)``, moving
    horizontally. As in the reference's plot, that shifts the third
    (mostly rotation) mode a little (3.47 to 3.30 Hz), leaves the vertical
    mode and adds a resonance just above ``fr`` (10.7 Hz: the mass also
    rocks the body).

    Parameters
    ----------
    spurious : bool
        Add the spurious resonance.
    **overrides
        Any key of :data:`TEST_MODEL_PARAMETERS`: ``l, h, la, ha`` [m],
        ``m, mr`` [kg], ``I`` [kg m^2], ``k`` [N/m] and ``c`` [N/(m/s)]
        (scalars, or 3 values, one per strut: unequal ``c/k`` gives a
        damping that is not a combination of ``M`` and ``K``), ``b``
        (strut body points, shape (3, 2) [m]), ``fr`` [Hz], ``cr``
        [N/(m/s)], ``spurious_point`` [m] (``None``: ``(0, h/2)``),
        ``spurious_dir`` [-].

    Returns
    -------
    MechanicalModel
        Inputs ``F1 F2 F3`` [N]; outputs ``L1 L2 L3`` [m] (``derivative=0``,
        relative to the ground); coordinates ``x, y, Rz`` (and ``r``);
        ground inputs ``Dwx Dwy Rwz`` [m/s^2, rad/s^2]; performance outputs
        ``Ax Ay Arz``, the absolute accelerations of the body.

    Raises
    ------
    TypeError
        For an unknown parameter name or a non-numeric value, or if
        ``spurious`` is not a bool.
    ValueError
        For a non-finite value, ``l, h, m, I, k, fr`` not positive, ``c,
        cr`` negative, ``mr`` not in ``(0, m)`` (with ``spurious``), a
        wrong shape of ``b``, of a per-strut value or of
        ``spurious_point``/``spurious_dir``, or a zero ``spurious_dir``.

    Examples
    --------
    >>> model = test_model()
    >>> G = model.statespace()
    >>> G.ninputs, G.noutputs, G.nstates
    (3, 3, 6)
    """
    from ._validate import as_real

    spurious = as_bool(spurious, "spurious")
    unknown = sorted(set(overrides) - set(TEST_MODEL_PARAMETERS))
    if unknown:
        raise TypeError(f"unknown test model parameter(s) {unknown}; known: "
                        f"{sorted(TEST_MODEL_PARAMETERS)}")
    p = dict(TEST_MODEL_PARAMETERS, **overrides)
    l, h, m, I, fr = (as_positive(p[key], key) for key in ("l", "h", "m", "I", "fr"))
    la, ha = as_real(p["la"], "la"), as_real(p["ha"], "ha")
    k = _per_strut(p["k"], "k", positive=True)
    c = _per_strut(p["c"], "c", positive=False)
    if p["b"] is None:
        b = np.array([[-l / 2, -ha], [-la, -h / 2], [la, -h / 2]])
    else:
        b = as_array(p["b"], "b", shape=(3, 2))
    s = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])
    J = kinematics.jacobian(b, s)
    names = dict(input_names=("F1", "F2", "F3"), output_names=("L1", "L2", "L3"),
                 ground_names=("Dwx", "Dwy", "Rwz"),
                 performance=(0, 1, 2), performance_names=("Ax", "Ay", "Arz"))
    K3, C3 = J.T @ (k[:, None] * J), J.T @ (c[:, None] * J)
    if not spurious:
        return MechanicalModel(M=np.diag([m, m, I]), K=K3, C=C3, Bq=J.T, Cq=J,
                               derivative=0, ground=np.eye(3),
                               dof_names=("x", "y", "Rz"), name="test_model",
                               **names)
    mr = as_positive(p["mr"], "mr")
    if mr >= m:
        raise ValueError(f"mr must be smaller than the total mass m={m:g} kg, "
                         f"got {mr:g}")
    cr = as_nonnegative(p["cr"], "cr")
    point = np.array([0.0, h / 2]) if p["spurious_point"] is None else \
        as_array(p["spurious_point"], "spurious_point", shape=(2,))
    e = as_array(p["spurious_dir"], "spurious_dir", shape=(2,))
    if np.linalg.norm(e) == 0:
        raise ValueError("spurious_dir must not be zero")
    e = e / np.linalg.norm(e)
    kr = (2 * np.pi * fr) ** 2 * mr
    lift = e @ kinematics.point_jacobian(point[None, :])   # body -> along e
    D = np.append(-lift, 1.0)                               # spring elongation
    pad = np.zeros((4, 4))
    pad[:3, :3] = K3
    K4 = pad + kr * np.outer(D, D)
    pad = np.zeros((4, 4))
    pad[:3, :3] = C3
    C4 = pad + cr * np.outer(D, D)
    return MechanicalModel(M=np.diag([m - mr, m - mr, I, mr]), K=K4, C=C4,
                           Bq=np.vstack([J.T, np.zeros((1, 3))]),
                           Cq=np.hstack([J, np.zeros((3, 1))]), derivative=0,
                           ground=np.vstack([np.eye(3), lift]),
                           dof_names=("x", "y", "Rz", "r"),
                           name="test_model_spurious", **names)
