"""F-curve keyframes in and out of Blender, in bulk (read for sampling, written by the bakes)."""

import ctypes

import bpy
import numpy as np

# Keyframe.interpolation as foreach_get/foreach_set see it (Blender's DNA values).
INTERPOLATION_CONSTANT, INTERPOLATION_LINEAR, INTERPOLATION_BEZIER = 0, 1, 2
EXTRAPOLATION = {"CONSTANT": 0, "LINEAR": 1}


# Keyframes in bulk -------------------------------------------------------------
#
# keyframe_points.foreach_get/foreach_set go through RNA one value at a time
# (about 20 ns a value: `co` has accessor functions and `interpolation` is an
# enum), which is most of the time of converting 10^6 keys. An F-curve's keys
# are one contiguous array of DNA BezTriple structs (72 bytes: vec[3][3] float
# = handle_left, co, handle_right as (frame, value, 0); then tilt, weight,
# radius; then ipo, the interpolation, at byte 48). Where that layout checks
# out on the curve at hand (the pointers of its keys, and its first and last
# key compared through RNA), keys are read and written there in
# bulk; otherwise, and for every other attribute, through foreach_get/set.

_BEZT_SIZE = 72
_BEZT = np.dtype({"names": ["vec", "ipo"], "formats": [("<f4", (3, 3)), "u1"], "offsets": [0, 48],
                  "itemsize": _BEZT_SIZE})
_INTERPOLATION_VALUES = {}


def _interpolation_value(name: str) -> int:
    if not _INTERPOLATION_VALUES:
        for item in bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items:
            _INTERPOLATION_VALUES[item.identifier] = item.value
    return _INTERPOLATION_VALUES[name]


def _bezt_view(kp, n: int):
    """The n keys of a keyframe_points collection as a writable numpy view of their
    BezTriple array, or None when they are not one array with the expected stride."""
    n = int(n)  # a numpy integer would make the pointer arithmetic below overflow (numpy >= 2)
    if n < 2:
        return None
    base = kp[0].as_pointer()
    if not base or kp[1].as_pointer() - base != _BEZT_SIZE or kp[n - 1].as_pointer() != base + (n - 1) * _BEZT_SIZE:
        return None
    return np.frombuffer((ctypes.c_ubyte * (n * _BEZT_SIZE)).from_address(base), dtype=_BEZT)


def _probe_keys(n: int):
    return (0, n - 1) if n > 1 else (0,)


def _matches_rna(kp, view) -> bool:
    """The view agrees with RNA on the probed keys (all of co, both handles, interpolation)."""
    vec, ipo = view["vec"], view["ipo"]
    for i in _probe_keys(len(view)):
        k = kp[i]
        # RNA gives the stored float32 values as Python floats: they compare exactly.
        if vec[i, :, :2].tolist() != [list(k.handle_left), list(k.co), list(k.handle_right)]:
            return False
        if int(ipo[i]) != _interpolation_value(k.interpolation):
            return False
    return True


def _read_raw(fc, n: int, out: dict, span: slice, verify: bool = True):
    """Keys from memory into out[...][span] (co, interpolation, and handles where they matter,
    see _uses_handles); None if the memory layout does not check out, else whether handles were read.
    verify: compare the first and last key with RNA (the layout, a property of the Blender build, already
    checked out on another curve of the same read when False; the keys' addresses are checked always)."""
    kp = fc.keyframe_points
    view = _bezt_view(kp, n)
    if view is None or (verify and not _matches_rna(kp, view)):
        return None
    vec = view["vec"]
    interp = out["interpolation"][span]
    interp[:] = view["ipo"]
    out["co"][span] = vec[:, 1, :2]
    if not _uses_handles(fc, interp):
        return False
    left, right = _handle_arrays(out)
    left[span] = vec[:, 0, :2]
    right[span] = vec[:, 2, :2]
    return True


def _handle_arrays(out: dict):
    if "handle_left" not in out:
        out["handle_left"] = np.empty_like(out["co"])
        out["handle_right"] = np.empty_like(out["co"])
    return out["handle_left"], out["handle_right"]


def _uses_handles(fc, interp) -> bool:
    """Handles matter for Bezier segments, and for linear extrapolation past an end key
    that is not LINEAR/CONSTANT."""
    return bool((interp[:-1] == INTERPOLATION_BEZIER).any()) or (
        fc.extrapolation == "LINEAR" and interp[-1] > INTERPOLATION_LINEAR)


def fcurve_key_arrays(fcurves):
    """Concatenated keyframe arrays of several F-curves, for rotkit.fcurves_sample.

    Returns dict co, handle_left, handle_right (K, 2) float64 as (frame, value),
    interpolation (K,) int32, key_counts (C,), extrapolation (C,). Where handles
    do not matter (see _uses_handles) they equal co; when they matter for no
    curve, handle_left and handle_right are co itself (one read-only array).
    """
    counts = np.array([len(fc.keyframe_points) for fc in fcurves], dtype=np.int32)
    total = int(counts.sum())
    out = {"co": np.empty((total, 2), dtype=np.float64), "interpolation": np.empty(total, dtype=np.int32)}
    plain = []  # spans whose handles are their keys
    start, verified = 0, False
    for fc, n in zip(fcurves, counts.tolist(), strict=True):
        span = slice(start, start + n)
        start += n
        used = _read_raw(fc, n, out, span, verify=not verified)
        verified = verified or used is not None
        if used is None:  # through RNA
            kp = fc.keyframe_points
            interp = out["interpolation"][span]
            kp.foreach_get("interpolation", interp)
            used = _uses_handles(fc, interp)
            names = ("co", "handle_left", "handle_right") if used else ("co",)
            for name in names:
                buf = np.empty(2 * n, dtype=np.float32)  # stored as float32 in Blender
                kp.foreach_get(name, buf)
                target = out["co"] if name == "co" else _handle_arrays(out)[name == "handle_right"]
                target[span] = buf.reshape(-1, 2)
        if not used:
            plain.append(span)
    if "handle_left" in out:
        for span in plain:
            out["handle_left"][span] = out["co"][span]
            out["handle_right"][span] = out["co"][span]
    else:
        out["co"].flags.writeable = False
        out["handle_left"] = out["handle_right"] = out["co"]
    out["key_counts"] = counts
    out["extrapolation"] = np.array([EXTRAPOLATION[fc.extrapolation] for fc in fcurves], dtype=np.int32)
    return out


def fcurve_native_ok(fc, interpolation=None) -> bool:
    """rotkit.fcurves_sample handles this curve (no modifiers, CONSTANT/LINEAR/BEZIER keys).

    interpolation: the curve's Keyframe.interpolation array if already read.
    """
    if len(fc.keyframe_points) == 0 or len(fc.modifiers) or fc.extrapolation not in EXTRAPOLATION:
        return False
    if interpolation is None:
        interpolation = np.empty(len(fc.keyframe_points), dtype=np.int32)
        fc.keyframe_points.foreach_get("interpolation", interpolation)
    return bool((np.asarray(interpolation[:-1]) <= INTERPOLATION_BEZIER).all())


_KEY_ATTRS = (("co", 2, np.float32), ("handle_left", 2, np.float32), ("handle_right", 2, np.float32),
              ("interpolation", 1, np.int32), ("handle_left_type", 1, np.int32),
              ("handle_right_type", 1, np.int32), ("easing", 1, np.int32))


def read_keys(fc) -> dict:
    """All keyframe attributes of fc as arrays (co and handles (K, 2), the rest (K,))."""
    n = len(fc.keyframe_points)
    out = {}
    for name, width, dtype in _KEY_ATTRS:
        buf = np.empty(n * width, dtype=dtype)
        fc.keyframe_points.foreach_get(name, buf)
        out[name] = buf.reshape(n, width) if width == 2 else buf
    return out


def write_keys(fc, keys: dict) -> None:
    """Replace fc's keyframes by `keys` (the layout read_keys returns), in bulk.

    Keys must be sorted by frame. When every key is LINEAR the handles are
    irrelevant to evaluation, so Blender's handle recalculation is skipped.
    """
    kp = fc.keyframe_points
    kp.clear()
    n = len(keys["co"])
    kp.add(n)
    default_handle = handle_type_value("AUTO_CLAMPED")  # what keyframe_points.add() makes, whatever the preferences
    all_linear = n > 0 and bool(np.all(keys["interpolation"] == INTERPOLATION_LINEAR))
    for name, _width, dtype in _KEY_ATTRS:
        if name == "easing" and not np.any(keys[name]):
            continue  # new keys already have AUTO easing
        if name.endswith("_type") and np.all(keys[name] == default_handle):
            continue  # ... and the preferences' handle type
        if all_linear and name.startswith("handle_") and not name.endswith("_type"):
            continue  # LINEAR keys never use their handles (an update recomputes them if needed)
        kp.foreach_set(name, np.ascontiguousarray(keys[name], dtype=dtype).ravel())
    if n and not all_linear:
        fc.update()


def handle_type_value(name: str, _values={}) -> int:  # noqa: B006 (a cache: the enum is fixed per Blender)
    """Keyframe handle type name -> the integer foreach_set expects."""
    if name not in _values:
        _values[name] = bpy.types.Keyframe.bl_rna.properties["handle_left_type"].enum_items[name].value
    return _values[name]


def linear_keys(frames: np.ndarray, values: np.ndarray) -> dict:
    """New LINEAR keys at (frames, values), handles on the keys and AUTO_CLAMPED
    (so switching them to Bezier later gives smooth handles)."""
    n = len(frames)
    co = np.column_stack([frames, values]).astype(np.float32)
    auto = handle_type_value("AUTO_CLAMPED")
    return {"co": co, "handle_left": co.copy(), "handle_right": co.copy(),
            "interpolation": np.full(n, INTERPOLATION_LINEAR, dtype=np.int32),
            "handle_left_type": np.full(n, auto, dtype=np.int32),
            "handle_right_type": np.full(n, auto, dtype=np.int32),
            "easing": np.zeros(n, dtype=np.int32)}


def replace_keys_in_range(fc, frames: np.ndarray, values: np.ndarray, tail=None) -> None:
    """LINEAR keys at (frames, values); keys outside [frames[0], frames[-1]] keep all their attributes.

    tail: None, or (a, b): the keys after the range (and the outgoing handle carried over at
    its end) get their values mapped v -> a v + b, for an Euler channel whose new end sits on
    another branch of the same rotation (see channels.write_channel).
    """
    old = read_keys(fc)
    f = old["co"][:, 0] if len(old["co"]) else np.empty(0)
    before, after = f < frames[0] - 1e-4, f > frames[-1] + 1e-4
    if not (before.any() or after.any()):  # the range covers every key: a plain replacement
        write_linear_keys(fc, frames, values)
        return
    keep = before | after
    new = linear_keys(frames, values)
    # The motion outside the range stays as it was: the kept keys' handles are frozen
    # (automatic handles would move with their new neighbours), and where an old key
    # sat on a range end next to kept keys, its outer handle and outgoing interpolation
    # carry over.
    free = handle_type_value("FREE")
    automatic = [handle_type_value("AUTO"), handle_type_value("AUTO_CLAMPED")]
    for side in ("handle_left_type", "handle_right_type"):
        old[side] = np.where(np.isin(old[side], automatic), free, old[side])
    start_hit = np.flatnonzero(np.abs(f - frames[0]) <= 1e-4)
    end_hit = np.flatnonzero(np.abs(f - frames[-1]) <= 1e-4)
    # Both handles of such an end key are FREE: an automatic handle on its baked (LINEAR) side
    # would turn the carried-over one with it.
    if before.any() and len(start_hit):
        i = start_hit[0]
        new["handle_left"][0] = old["handle_left"][i]
        new["handle_left_type"][0] = free
        new["handle_right_type"][0] = free
    if tail is not None and after.any():
        a, b = tail
        for name in ("co", "handle_left", "handle_right"):
            old[name][after, 1] = a * old[name][after, 1] + b
        for i in end_hit:
            old["handle_right"][i, 1] = a * old["handle_right"][i, 1] + b
    if after.any() and len(end_hit):
        i = end_hit[0]
        new["handle_right"][-1] = old["handle_right"][i]
        new["handle_right_type"][-1] = free
        new["handle_left_type"][-1] = free
        new["interpolation"][-1] = old["interpolation"][i]
    merged = {k: np.concatenate([old[k][keep], new[k]]) for k in new}
    order = np.argsort(merged["co"][:, 0], kind="stable")
    write_keys(fc, {k: v[order] for k, v in merged.items()})


def write_linear_keys(fc, frames: np.ndarray, values: np.ndarray) -> None:
    """Replace all of fc's keys with LINEAR keys at (frames, values), in bulk (frames ascending).

    Written: positions, interpolation and (in memory, when the layout checks
    out) handles on the keys. New keys already have AUTO_CLAMPED handles and
    AUTO easing; their handles are recomputed by any later update.
    """
    kp = fc.keyframe_points
    kp.clear()
    n = len(frames)
    kp.add(n)
    co = np.empty((n, 2), dtype=np.float32)
    co[:, 0] = frames
    co[:, 1] = values
    view = _bezt_view(kp, n)
    if view is not None and _layout_holds(kp, view):
        view["vec"][:, :, :2] = co[:, None, :]  # handles on the key: left, co, right
        view["ipo"] = INTERPOLATION_LINEAR
        if all(tuple(kp[i].co) == (float(co[i, 0]), float(co[i, 1])) and kp[i].interpolation == "LINEAR"
               for i in _probe_keys(n)):  # ... and RNA sees what was written
            return
    flat = co.ravel()
    for name in ("co", "handle_left", "handle_right"):  # as the in-memory path: handles on the key
        kp.foreach_set(name, flat)
    kp.foreach_set("interpolation", np.full(n, INTERPOLATION_LINEAR, dtype=np.int32))


_BEZT_HANDLES = np.dtype({"names": ["vec", "ipo", "h1", "h2"], "formats": [("<f4", (3, 3)), "u1", "u1", "u1"],
                          "offsets": [0, 48, 49, 50], "itemsize": _BEZT_SIZE})


def write_bezier_keys(fc, frames: np.ndarray, values: np.ndarray, handle_left: np.ndarray,
                      handle_right: np.ndarray, aligned: np.ndarray) -> None:
    """Replace all of fc's keys with BEZIER keys at (frames, values) with the given handles ((K, 2) each,
    (frame, value)), in bulk (frames ascending). Handles are ALIGNED where they are (the slopes on both
    sides agree: `aligned`, (K,) bool), FREE where not (a kink); no handle recalculation (fc.update) moves them."""
    n = len(frames)
    vec = np.empty((n, 3, 2), dtype=np.float32)
    vec[:, 0] = handle_left
    vec[:, 1, 0], vec[:, 1, 1] = frames, values
    vec[:, 2] = handle_right
    write_bezier_vec(fc, vec, aligned)


def write_bezier_vec(fc, vec: np.ndarray, aligned: np.ndarray) -> None:
    """write_bezier_keys of vec (K, 3, 2) float32: (handle_left, co, handle_right) per key."""
    kp = fc.keyframe_points
    kp.clear()
    n = len(vec)
    kp.add(n)
    types = np.where(aligned, handle_type_value("ALIGNED"), handle_type_value("FREE")).astype(np.int32)
    base = _bezt_view(kp, n)
    if base is not None and _layout_holds(kp, base):
        view = np.frombuffer(base.data, dtype=_BEZT_HANDLES)
        view["vec"][:, :, :2] = vec
        view["ipo"] = INTERPOLATION_BEZIER
        view["h1"] = types
        view["h2"] = types
        if all(tuple(kp[i].co) == (float(vec[i, 1, 0]), float(vec[i, 1, 1])) and
               tuple(kp[i].handle_left) == (float(vec[i, 0, 0]), float(vec[i, 0, 1])) and
               kp[i].interpolation == "BEZIER" and handle_type_value(kp[i].handle_left_type) == types[i] and
               handle_type_value(kp[i].handle_right_type) == types[i] for i in _probe_keys(n)):
            return  # ... and RNA sees what was written
    kp.foreach_set("co", np.ascontiguousarray(vec[:, 1]).ravel())
    kp.foreach_set("handle_left_type", types)
    kp.foreach_set("handle_right_type", types)
    kp.foreach_set("handle_left", np.ascontiguousarray(vec[:, 0]).ravel())
    kp.foreach_set("handle_right", np.ascontiguousarray(vec[:, 2]).ravel())
    kp.foreach_set("interpolation", np.full(n, INTERPOLATION_BEZIER, dtype=np.int32))


def _layout_holds(kp, view) -> bool:
    """Before writing fresh keys in memory: give the probed keys distinct values through
    RNA (every field that is written) and find them in the view where the layout says."""
    for j, i in enumerate(_probe_keys(len(view))):
        k = kp[i]
        k.handle_left = (j - 0.25, 3.5 + j)
        k.co = (j + 0.5, -1.75 - j)
        k.handle_right = (j + 1.125, 7.0 + j)
        k.interpolation = ("CONSTANT", "LINEAR")[j % 2]
    return _matches_rna(kp, view)



def all_constant(fc) -> bool:
    """fc has keys and every one is CONSTANT (stepped)."""
    n = len(fc.keyframe_points)
    interp = np.empty(n, dtype=np.int32)
    fc.keyframe_points.foreach_get("interpolation", interp)
    return n > 0 and bool(np.all(interp == INTERPOLATION_CONSTANT))


_AUTOMATIC_HANDLES = ("AUTO", "AUTO_CLAMPED", "VECTOR")  # handle types Blender recomputes from the neighbours


def _automatic(types: np.ndarray, _table=[]) -> np.ndarray:  # noqa: B006 (a cache: the enum is fixed)
    """Which of the handle types (their integer values, 0-255) are _AUTOMATIC_HANDLES."""
    if not _table:
        _table.append(np.isin(np.arange(256), [handle_type_value(t) for t in _AUTOMATIC_HANDLES]))
    return _table[0][types]


def set_key_points(fc, co: np.ndarray, handle_left: np.ndarray, handle_right: np.ndarray, free=None) -> None:
    """Move fc's existing keys and handles to co, handle_left, handle_right ((K, 2) as (frame, value), K
    the number of keys, frames still ascending), in bulk: in memory where the layout checks out, else
    through foreach_set. free: (K,) bool or None: those keys' automatic handles (AUTO, AUTO_CLAMPED,
    VECTOR) become FREE, so a handle recalculation keeps them where they are put. Nothing else
    (interpolation, other handle types) changes; no handle recalculation."""
    kp = fc.keyframe_points
    n = len(kp)
    if len(co) != n:
        raise ValueError(f"{fc.data_path}[{fc.array_index}]: {len(co)} key points for {n} keys")
    free = None if free is None or not np.any(free) else np.asarray(free, dtype=bool)
    view = _bezt_view(kp, n)
    if view is not None and _matches_rna(kp, view):
        vec = view["vec"]
        vec[:, 0, :2], vec[:, 1, :2], vec[:, 2, :2] = handle_left, co, handle_right
        types = view.view(_BEZT_HANDLES) if free is not None else None
        hit = np.flatnonzero(free) if free is not None else ()  # usually few keys: only those touched
        for side in ("h1", "h2") if free is not None else ():
            field = types[side]
            field[hit[_automatic(field[hit])]] = handle_type_value("FREE")
        if all(tuple(kp[i].co) == (float(np.float32(co[i, 0])), float(np.float32(co[i, 1]))) and
               (types is None or (handle_type_value(kp[i].handle_left_type), handle_type_value(
                   kp[i].handle_right_type)) == (types["h1"][i], types["h2"][i])) for i in _probe_keys(n)):
            return  # ... and RNA sees what was written
    for side in ("handle_left_type", "handle_right_type") if free is not None else ():
        types = np.empty(n, dtype=np.int32)
        kp.foreach_get(side, types)
        types[free & _automatic(types)] = handle_type_value("FREE")
        kp.foreach_set(side, types)
    for name, values in (("co", co), ("handle_left", handle_left), ("handle_right", handle_right)):
        kp.foreach_set(name, np.ascontiguousarray(values, dtype=np.float32).ravel())
