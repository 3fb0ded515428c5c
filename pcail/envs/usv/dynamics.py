"""3-DOF manoeuvring model of the survey boat, vectorised over a batch of boats.

Frames: the lake frame has x east, y north and the heading ``psi`` counted
counter-clockwise from +x; the body frame has x forward and y to port. The state
of a boat is its pose ``eta = (x, y, psi)`` and its velocity relative to the
water ``nu_r = (u_r, v_r, r)`` (surge, sway, yaw rate) in the body frame.

With a constant, irrotational water current ``V_c`` (lake frame), Fossen's
manoeuvring model can be written in the relative velocity alone (Fossen, 2021,
*Handbook of Marine Craft Hydrodynamics and Motion Control*, Sec. 10.3)::

    M nu_r' + C(nu_r) nu_r + D(nu_r) nu_r = tau
    eta' = R(psi) nu_r + (V_c, 0)

with, for a port-starboard and fore-aft symmetric hull with its centre of
gravity at the body origin,

- ``M = M_RB + M_A = diag(m - X_u', m - Y_v', I_z - N_r') = diag(m11, m22, m33)``
  (rigid body plus added mass),
- ``C(nu) nu = (-m22 v r, m11 u r, (m22 - m11) u v)`` (rigid-body and added-mass
  Coriolis and centripetal terms),
- ``D(nu) = diag(X_u + X_|u|u |u|, Y_v + Y_|v|v |v|, N_r + N_|r|r |r|)`` (linear and
  quadratic damping),
- ``tau = (T_L + T_R, 0, b (T_R - T_L))`` from two fixed thrusters at ``+-b``
  abeam, each ``T = T_fwd a`` for a command ``a >= 0`` and ``T = T_rev a`` for
  ``a < 0`` (the propellers push less astern).

One physics step of length ``dt`` is semi-implicit: damping is taken implicitly
in the new velocity, Coriolis terms and thrust explicitly,

    nu_r[k+1] = (M nu_r[k] + dt (tau - C(nu_r[k]) nu_r[k])) / (M + dt D(nu_r[k])),

and the pose follows with the new velocity (symplectic Euler),
``eta[k+1] = eta[k] + dt (R(psi[k]) nu_r[k+1] + (V_c, 0))``. The implicit
damping keeps the step stable for any ``dt``. The step is first-order: at
0.1 s it reaches the same steady motions as a fine RK4 integration and strays
from it by at most about 6 cm/s right after full-thrust reversals.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np


@dataclasses.dataclass(frozen=True)
class VesselParams:
    """Physical constants of the boat (a 3 m, 80 kg twin-thruster survey USV)."""

    mass: float = 80.0
    """Rigid-body mass m in kg."""
    inertia: float = 40.0
    """Yaw moment of inertia I_z in kg m^2."""
    added_mass: tuple[float, float, float] = (8.0, 40.0, 10.0)
    """Added mass (-X_u', -Y_v', -N_r') in kg, kg and kg m^2."""
    linear_damping: tuple[float, float, float] = (20.0, 80.0, 40.0)
    """Linear damping (X_u, Y_v, N_r) in N s/m, N s/m and N m s."""
    quadratic_damping: tuple[float, float, float] = (20.0, 100.0, 20.0)
    """Quadratic damping (X_|u|u, Y_|v|v, N_|r|r) in N s^2/m^2, ..., N m s^2."""
    thrust_forward: float = 60.0
    """Thrust of one thruster at command +1, in N (top speed 2 m/s)."""
    thrust_reverse: float = 30.0
    """Thrust of one thruster at command -1, in N (astern is weaker)."""
    thruster_offset: float = 0.5
    """Lateral distance b of each thruster from the centre line, in m."""
    hull_radius: float = 1.0
    """Radius of the circle that stands for the hull in collision checks, in m."""

    @functools.cached_property
    def mass_matrix(self) -> np.ndarray:
        """Diagonal ``(m11, m22, m33)`` of ``M = M_RB + M_A``, shape (3,)."""
        rigid = np.array([self.mass, self.mass, self.inertia])
        return rigid + np.asarray(self.added_mass)

    @functools.cached_property
    def coriolis_coefficients(self) -> np.ndarray:
        """``k`` with ``C(nu) nu = k * (v r, u r, u v)``: ``(-m22, m11, m22 - m11)``."""
        m11, m22, _ = self.mass_matrix
        return np.array([-m22, m11, m22 - m11])

    @functools.cached_property
    def damping_coefficients(self) -> np.ndarray:
        """Rows (linear, quadratic) of the damping coefficients, shape (2, 3)."""
        return np.array([self.linear_damping, self.quadratic_damping])

    @functools.cached_property
    def thrust_allocation(self) -> np.ndarray:
        """``A`` (2, 3) with ``tau = (T_L, T_R) A``."""
        b = self.thruster_offset
        return np.array([[1.0, 0.0, -b], [1.0, 0.0, b]])


def thrust(acts: np.ndarray, vessel: VesselParams) -> np.ndarray:
    """Generalised force ``tau`` of the twin thrusters.

    Args:
        acts: commands ``(left, right)`` in [-1, 1], shape (B, 2).
        vessel: the boat's constants.

    Returns:
        ``tau = (X, Y, N)`` in N, N and N m, shape (B, 3).
    """
    gain = np.where(acts >= 0.0, vessel.thrust_forward, vessel.thrust_reverse)
    return (gain * acts) @ vessel.thrust_allocation


def physics_step(
    pose: np.ndarray,
    nu_r: np.ndarray,
    tau: np.ndarray,
    current: np.ndarray,
    vessel: VesselParams,
    dt: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Advance every boat by one semi-implicit step (see module docstring).

    Args:
        pose: ``(x, y, psi)`` per boat, shape (B, 3).
        nu_r: velocity relative to the water ``(u_r, v_r, r)``, shape (B, 3).
        tau: thrust forces and moment, shape (B, 3).
        current: water velocity in the lake frame, shape (B, 2).
        vessel: the boat's constants.
        dt: step length in s.

    Returns:
        The new ``(pose, nu_r)`` (new arrays); ``psi`` wrapped to [-pi, pi).
    """
    masses = vessel.mass_matrix
    coriolis = vessel.coriolis_coefficients * nu_r[:, _FIRST] * nu_r[:, _SECOND]
    linear, quadratic = vessel.damping_coefficients
    damping = linear + quadratic * np.abs(nu_r)
    nu_r = (masses * nu_r + dt * (tau - coriolis)) / (masses + dt * damping)
    cos, sin = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    u, v = nu_r[:, 0], nu_r[:, 1]
    pose = pose.copy()
    pose[:, 0] += dt * (cos * u - sin * v + current[:, 0])
    pose[:, 1] += dt * (sin * u + cos * v + current[:, 1])
    pose[:, 2] = wrap_angle(pose[:, 2] + dt * nu_r[:, 2])
    return pose, nu_r


_FIRST = np.array([1, 0, 0])
_SECOND = np.array([2, 2, 1])
"""Index pairs giving ``(v r, u r, u v)`` from ``(u, v, r)``."""


def ground_velocity(
    pose: np.ndarray, nu_r: np.ndarray, current: np.ndarray
) -> np.ndarray:
    """Body-frame velocity over ground, ``nu = nu_r + (R(psi)^T V_c, 0)``, (B, 3)."""
    cos, sin = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    nu = nu_r.copy()
    nu[:, 0] += cos * current[:, 0] + sin * current[:, 1]
    nu[:, 1] += cos * current[:, 1] - sin * current[:, 0]
    return nu


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Angles wrapped to [-pi, pi)."""
    return (angle + np.pi) % (2.0 * np.pi) - np.pi
