"""Bake Free Spin: a mesh object tossed into free flight, keyed.

For each object: its world-space mass properties at the first frame (the evaluated mesh, as Compute
Mass Properties integrates it), the initial angular velocity (entered in world or the object's own
axes, or the object's animation's at that frame) and the velocity of its center of mass; the free
spin (core.spin, rotkit.spin_integrate) turns the body about its center of mass, which moves in a
straight line, and the object's location and rotation channels are keyed every frame, in its
rotation mode. Every object is planned first and written only when all succeeded, so a bad one
changes nothing.
"""

import json
from dataclasses import dataclass, field

import numpy as np

import rotkit

from ...blender import action_api, bodies, channels, poses, transforms
from ...core import rotation_modes, spin
from ...core.spin import SpinError, SpinOptions
from ...core.targets import Target

RECORD = "rotkit_free_spin"  # the last bake's parameters on the object (JSON), for Spin Report

__all__ = ["SpinError", "SpinOptions", "SpinPlan", "Velocity", "bake", "plan"]


@dataclass
class Velocity:
    """The initial state: source 'WORLD' / 'LOCAL' (omega entered in those axes, v in world axes)
    or 'ANIMATION' (both from the object's animation at the first frame)."""

    source: str = "WORLD"
    omega: tuple = (0.0, 0.0, 0.0)  # rad/s
    linear: tuple = (0.0, 0.0, 0.0)  # scene units/s, world axes


@dataclass
class SpinPlan:
    ob: object
    frames: np.ndarray
    location: np.ndarray  # (3, M)
    rotation: np.ndarray  # (k, M) in the object's rotation mode
    rotation_prop: str
    body: spin.Body
    omega0: np.ndarray
    v0: np.ndarray
    motion: spin.Motion
    notes: list = field(default_factory=list)


def _check(ob, opts: SpinOptions) -> None:
    """SpinError for what the bake cannot key, naming ob."""
    name = ob.name
    action = action_api.action_of(ob)
    if ob.library is not None or (action is not None and action.library is not None):
        raise SpinError(f"{name}: linked library data cannot be changed")
    if ob.type != "MESH":
        raise SpinError(f"{name}: is not a mesh (a free spin needs a solid mesh)")
    if any(ob.lock_location) or any(ob.lock_rotation) or (
            ob.rotation_mode in ("QUATERNION", "AXIS_ANGLE") and ob.lock_rotation_w):
        raise SpinError(f"{name}: its location or rotation is locked; unlock it to bake a free spin")
    if len(ob.constraints):
        raise SpinError(f"{name}: has constraints, which would move it off the baked spin; remove or apply them")
    if ob.rigid_body is not None:
        raise SpinError(f"{name}: is a rigid body, whose simulation would replace the baked keys; remove it "
                        "(Physics > Rigid Body) first")
    why = bodies.moving_parent(ob)
    if why:
        raise SpinError(f"{name}: {why}")
    target = Target(ob, ob, "")
    why = poses.delta_animation(target)
    if why:
        raise SpinError(f"{name}: {why}")
    mode = ob.rotation_mode
    paths = {"location", rotation_modes.rotation_path(mode)[0]}
    ad = ob.animation_data
    if ad is not None:
        for d in ad.drivers:
            if d.data_path in paths:
                raise SpinError(f"{name}: {d.data_path}[{d.array_index}] is driven; remove the driver first")
    locked = action_api.locked_fcurves(ob, paths)
    if locked:
        raise SpinError(f"{name}: its F-curve(s) {', '.join(locked)} are locked; unlock them to bake")
    for fc in action_api.curves_on(ob, paths):
        if len(fc.modifiers):
            raise SpinError(f"{name}: {fc.data_path}[{fc.array_index}] has F-curve modifiers, which would apply "
                            "on top of the baked keys; apply or remove them first")


def _initial_velocity(scene, ob, vel: Velocity, body: spin.Body, opts: SpinOptions, rotation0):
    """(omega (3,), v (3,)) in world axes at the first frame."""
    if vel.source == "ANIMATION":
        if action_api.action_of(ob) is None:
            raise SpinError(f"{ob.name}: has no animation to take the initial velocity from; enter it instead")
        # Central differences half and a quarter frame either side, extrapolated (Richardson): exact
        # for a steady turn, and for a point carried round an arc to fourth order in the step.
        local_com = np.linalg.solve(transforms.matrix_to_array(ob.matrix_world), np.append(body.center, 1.0))[:3]
        f = opts.frame_start
        q, c = bodies.world_poses(scene, ob, [f - 0.5, f + 0.5, f - 0.25, f + 0.25], local_com)
        w1, v1 = spin.velocities_from_poses(q[0], q[1], c[0], c[1], 1.0 / opts.fps)
        w2, v2 = spin.velocities_from_poses(q[2], q[3], c[2], c[3], 0.5 / opts.fps)
        return (4.0 * w2 - w1) / 3.0, (4.0 * v2 - v1) / 3.0
    return spin.world_omega(vel.omega, vel.source, rotation0), np.asarray(vel.linear, dtype=np.float64)


def plan(scene, ob, vel: Velocity, opts: SpinOptions, depsgraph_at_start) -> SpinPlan:
    """The keys of one object (the scene at opts.frame_start); raises SpinError, changes nothing."""
    _check(ob, opts)
    try:
        result = bodies.world_mass_properties(ob, depsgraph_at_start)
    except rotkit.MeshError as err:
        raise SpinError(f"{ob.name}: {err} (a free spin needs a closed mesh)") from None
    except ValueError as err:
        raise SpinError(f"{ob.name}: {err}") from None
    body = spin.Body.of(result, ob.name)
    rotation0 = bodies.world_rotation(ob)
    omega0, v0 = _initial_velocity(scene, ob, vel, body, opts, rotation0)
    motion = spin.simulate(body, omega0, v0, opts)
    mode = ob.rotation_mode
    prop, _ = rotation_modes.rotation_path(mode)
    start = np.array(getattr(ob, prop), dtype=np.float64)
    q_basis = rotation_modes.quats_from_channels(start[:, None], mode)[0]
    loc, q = spin.channels(motion, bodies.parent_space(ob), np.array(ob.location), q_basis,
                           poses.deltas(Target(ob, ob, "")), ob.name)
    rot = spin.rotation_channels(q, mode, start)
    notes = [spin.intermediate_axis_note(body, omega0)] if np.any(omega0) else []
    return SpinPlan(ob, motion.frames, loc, rot, prop, body, omega0, v0, motion, notes)


def apply(p: SpinPlan, opts: SpinOptions) -> None:
    """Write a plan's keys (in bulk) and record its parameters on the object (for Spin Report)."""
    channels.write_channel(p.ob, p.ob, "", "location", p.frames, p.location)
    channels.write_channel(p.ob, p.ob, "", p.rotation_prop, p.frames, p.rotation)
    p.ob[RECORD] = json.dumps({
        "frame_start": opts.frame_start, "frame_end": opts.frame_end, "fps": opts.fps, "substeps": opts.substeps,
        "method": opts.method, "omega": p.omega0.tolist(), "velocity": p.v0.tolist(), "mass": p.body.mass,
        "center": p.body.center.tolist(), "moments": p.body.moments.tolist(), "frame": p.body.frame.tolist()})


def recorded(ob):
    """(Body, omega0, SpinOptions) of ob's last Bake Free Spin, or None."""
    text = ob.get(RECORD)
    if not isinstance(text, str):
        return None
    try:
        r = json.loads(text)
        body = spin.Body(float(r["mass"]), np.array(r["center"]), np.array(r["moments"]), np.array(r["frame"]))
        opts = SpinOptions(int(r["frame_start"]), int(r["frame_end"]), float(r["fps"]), int(r["substeps"]),
                           str(r["method"]))
        return body, np.array(r["omega"], dtype=np.float64), opts
    except (KeyError, TypeError, ValueError):
        return None


def bake(scene, objects, vel: Velocity, opts: SpinOptions, depsgraph_for):
    """Plan every object, then write all; returns (plans, errors). Nothing is written if any fails.
    depsgraph_for(ob): the evaluated depsgraph at the first frame (the scene is set there)."""
    try:
        opts.check()
    except SpinError as err:
        return [], [str(err)]
    targets = [Target(ob, ob, "") for ob in objects]
    errors = action_api.shared_action_errors(targets) + action_api.played_by_nla_errors(targets)
    if errors:
        return [], errors
    frame, sub = scene.frame_current, scene.frame_subframe
    plans = []
    try:
        scene.frame_set(opts.frame_start)
        for ob in objects:
            try:
                plans.append(plan(scene, ob, vel, opts, depsgraph_for(ob)))
            except SpinError as err:
                errors.append(str(err))
            except ValueError as err:  # rotkit's own validation
                errors.append(f"{ob.name}: {err}")
    finally:
        scene.frame_set(frame, subframe=sub)
    if errors:
        return [], errors
    for p in plans:
        apply(p, opts)
    return plans, []
