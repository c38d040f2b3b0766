"""Bake Free Spin on plain arrays: a free rigid body's motion (torque-free spin about its center of
mass, the center moving in a straight line) from its world-space mass properties, turned into an
object's location and rotation channels; and the Spin Report's series (energy and |L| drift of the
four methods, the polhode).

Conventions (rotkit.spin_integrate): quaternions [w, x, y, z], body-to-world; angular velocities in
world axes, rad/s; times in seconds (frames / fps). The body frame is the principal frame, so the
moments are the principal moments and q0 the principal orientation in world space.

The world motion of a frame k is the rigid map D_k(x) = c_k + Q_k (x - c_0) (Q_k = q_k q_0^-1, c_k the
center of mass). An object under a (static) parent space P = parent.matrix_world @
matrix_parent_inverse has matrix_world = P @ basis, so its basis moves by E_k = P^-1 D_k P, which is
rigid when P's 3x3 part is a rotation times a uniform scale (mirrored or not).
"""

from dataclasses import dataclass

import numpy as np

import rotkit

from . import rotation_modes, screw

METHODS = ("exact", "rk4", "implicit", "euler")
AXES = ("WORLD", "LOCAL")


class SpinError(ValueError):
    """A target that cannot be baked; the message names it and the problem."""


@dataclass
class SpinOptions:
    frame_start: int
    frame_end: int
    fps: float
    substeps: int = 8
    method: str = "exact"

    def check(self) -> None:
        if self.frame_end <= self.frame_start:
            raise SpinError(f"the frame range {self.frame_start}-{self.frame_end} is empty; the end must be after "
                            "the start")
        if self.substeps < 1:
            raise SpinError(f"sub-steps must be at least 1 (got {self.substeps})")
        if not (np.isfinite(self.fps) and self.fps > 0):
            raise SpinError(f"the frame rate must be positive (got {self.fps})")
        if self.method not in METHODS:
            raise SpinError(f"unknown method '{self.method}' (one of {', '.join(METHODS)})")

    @property
    def dt(self) -> float:
        """The integration step, seconds."""
        return 1.0 / (self.fps * self.substeps)

    @property
    def frames(self) -> np.ndarray:
        return np.arange(self.frame_start, self.frame_end + 1, dtype=np.float64)


@dataclass
class Body:
    """A rigid body's mass properties in world space (at the bake's first frame)."""

    mass: float
    center: np.ndarray  # (3,) center of mass
    moments: np.ndarray  # (3,) principal moments
    frame: np.ndarray  # (4,) principal orientation [w, x, y, z]: body (principal) axes -> world

    @staticmethod
    def of(result, label: str) -> "Body":
        """From a rotkit.mass_properties result of the world-space mesh; SpinError when it has no mass."""
        mass = float(result.mass)
        moments = np.asarray(result.principal_moments, dtype=np.float64)
        if not (np.isfinite(mass) and mass > 0.0) or not np.all(np.isfinite(moments)):
            raise SpinError(f"{label}: its mesh encloses no volume (mass {mass:.3g}); a free spin needs a solid "
                            "(closed mesh)")
        if np.any(moments <= 1e-12 * max(float(moments.max()), 1e-300)):
            listed = ", ".join(f"{m:.3g}" for m in moments)
            raise SpinError(f"{label}: its inertia is degenerate (principal moments {listed}): a line or point of "
                            "mass has no free spin")
        return Body(mass, np.asarray(result.center_of_mass, dtype=np.float64), moments,
                    np.asarray(result.principal_orientation, dtype=np.float64))


def world_omega(omega, axes: str, object_rotation) -> np.ndarray:
    """The angular velocity in world axes: `omega` as entered in world axes, or in the object's own
    (LOCAL) axes, whose world orientation is object_rotation [w, x, y, z]."""
    omega = np.asarray(omega, dtype=np.float64)
    if axes == "WORLD":
        return omega.copy()
    if axes == "LOCAL":
        return rotkit.quat_rotate(object_rotation, omega)
    raise SpinError(f"unknown axes '{axes}' (one of {', '.join(AXES)})")


def velocities_from_poses(q_before, q_after, c_before, c_after, dt: float):
    """(omega (3,), v (3,)): central differences of two world poses dt seconds apart (the world
    orientation [w, x, y, z] and the center of mass at each): omega from the rotation between them."""
    rel = rotkit.quat_mul(q_after, rotkit.quat_conj(q_before))
    if rel[0] < 0.0:
        rel = -rel
    axis, angle = rotkit.axis_angle_from_quat(rel)
    omega = np.asarray(axis) * float(angle) / dt
    v = (np.asarray(c_after, dtype=np.float64) - np.asarray(c_before, dtype=np.float64)) / dt
    return omega, v


@dataclass
class Motion:
    """A baked free spin, per frame: the world rotation since the start Q (M, 4), the center of mass
    c (M, 3), the world angular velocity omega (M, 3) and the body orientation q (M, 4)."""

    frames: np.ndarray
    rotation: np.ndarray
    center: np.ndarray
    omega: np.ndarray
    orientation: np.ndarray


def simulate(body: Body, omega0, v0, opts: SpinOptions) -> Motion:
    """Integrate the free spin over the frame range at opts.substeps steps a frame (the exact method: its
    closed form at every frame); one sample a frame."""
    opts.check()
    omega0 = np.asarray(omega0, dtype=np.float64)
    v0 = np.asarray(v0, dtype=np.float64)
    for name, value in (("angular velocity", omega0), ("linear velocity", v0)):
        if value.shape != (3,) or not np.all(np.isfinite(value)):
            raise SpinError(f"the initial {name} must be three finite numbers (got {value.tolist()})")
    n = opts.frame_end - opts.frame_start
    # 'exact' is the closed form at each time, so it needs no sub-steps: one evaluation a frame.
    sub = 1 if opts.method == "exact" else opts.substeps
    q, w = rotkit.spin_integrate(body.moments, body.frame, omega0, 1.0 / (opts.fps * sub), n * sub, opts.method)
    q, w = q[::sub], w[::sub]
    rel = rotkit.quat_mul(q, rotkit.quat_conj(body.frame))
    rel = rotkit.quat_continuity(rel / np.linalg.norm(rel, axis=1, keepdims=True))
    t = np.arange(n + 1, dtype=np.float64)[:, None] / opts.fps
    return Motion(opts.frames, rel, body.center + t * v0, w, q)


def parent_similarity(parent_space, label: str):
    """(scale s, rotation-or-mirror Rp (3, 3), translation (3,)) of a parent space P (4x4) whose 3x3
    part is s * Rp; SpinError when it is sheared or scaled unevenly (a rigid spin in world space is
    no rigid change of the channels then)."""
    p = np.asarray(parent_space, dtype=np.float64)
    a = p[:3, :3]
    det = float(np.linalg.det(a))
    if not np.isfinite(det) or abs(det) < 1e-30:
        raise SpinError(f"{label}: its parent space has zero scale")
    s = abs(det) ** (1.0 / 3.0)
    r = a / s
    if np.abs(r.T @ r - np.eye(3)).max() > 1e-5:
        raise SpinError(f"{label}: its parent space is scaled unevenly or sheared (a parent with non-uniform "
                        "scale); a rigid spin cannot be keyed under it: apply the parent's scale, or unparent")
    return s, r, p[:3, 3].copy()


def channels(motion: Motion, parent_space, basis_location, basis_rotation, deltas, label: str):
    """The location (3, M) and rotation quaternions (M, 4) of the channels that move an object along
    `motion`: its basis at the first frame is basis_location (3,) and the quaternion basis_rotation
    [w, x, y, z] (its channels), with static delta transforms `deltas` (screw.Deltas or None) on top."""
    s, rp, tp = parent_similarity(parent_space, label)
    qm = rotkit.matrix_from_quat(motion.rotation)  # (M, 3, 3) world rotations since the start
    er = rp.T @ qm @ rp  # (M, 3, 3) Rp^T Q Rp: the rotation in the parent space
    c0 = motion.center[0]
    et = (motion.center - tp - qm @ (c0 - tp)) @ rp / s  # rows: Rp^T (c_k - tp - Q_k (c0 - tp)) / s
    loc0, q0, _ = screw.with_deltas(deltas, np.asarray(basis_location, dtype=np.float64)[:, None],
                                    np.asarray(basis_rotation, dtype=np.float64)[None, :], np.ones((3, 1)))
    loc = (er @ loc0[:, 0] + et).T
    q = rotkit.quat_mul(rotkit.quat_from_matrix(er), q0[0])
    loc, q, _ = screw.without_deltas(deltas, loc, q, np.ones((3, len(q))), None)
    return loc, q / np.linalg.norm(q, axis=1, keepdims=True)


def rotation_channels(q, mode: str, start) -> np.ndarray:
    """(k, M) channel values in rotation mode `mode`, continuous (Euler unwrapped, quaternion signs
    kept, axis-angle without flips) and starting near `start`, the channels' values at the first frame."""
    return rotation_modes.channels_from_quats(q, mode, start=start)


# --- Spin Report: the four methods' drift and the polhode ---------------------------------------


@dataclass
class Drift:
    """Per method: times (N,), relative energy and |L| drift (N,) each, and the body angular
    velocity (N, 3) (the polhode)."""

    times: np.ndarray
    energy: dict
    momentum: dict
    body_omega: dict
    moments: np.ndarray
    energy0: float


def drift(body: Body, omega0, dt: float, steps: int, methods=METHODS) -> Drift:
    """Integrate the spin with each method over `steps` steps of dt and measure, at every step, the
    relative change of the kinetic energy and of |L| (world angular momentum) from the start."""
    omega0 = np.asarray(omega0, dtype=np.float64)
    e0 = float(rotkit.spin_energy(body.moments, body.frame, omega0))
    l0 = float(np.linalg.norm(rotkit.spin_momentum(body.moments, body.frame, omega0)))
    if not (e0 > 0.0):
        raise SpinError("the body does not spin (zero angular velocity): no drift to show")
    out = Drift(np.arange(steps + 1) * dt, {}, {}, {}, body.moments.copy(), e0)
    for m in methods:
        q, w = rotkit.spin_integrate(body.moments, body.frame, omega0, dt, steps, m)
        out.energy[m] = rotkit.spin_energy(body.moments, q, w) / e0 - 1.0
        out.momentum[m] = np.linalg.norm(rotkit.spin_momentum(body.moments, q, w), axis=-1) / l0 - 1.0
        out.body_omega[m] = rotkit.quat_rotate(rotkit.quat_conj(q), w)
    return out


def intermediate_axis_note(body: Body, omega0) -> str:
    """Which principal axis the spin starts closest to, in words (the middle one is unstable)."""
    wb = rotkit.quat_rotate(rotkit.quat_conj(body.frame), np.asarray(omega0, dtype=np.float64))
    order = np.argsort(body.moments)
    k = int(np.argmax(np.abs(wb)))
    which = ("minor", "intermediate", "major")[int(np.flatnonzero(order == k)[0])]
    return f"mostly about its {which} axis (moment {body.moments[k]:.4g})"
