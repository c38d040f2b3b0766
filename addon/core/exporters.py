"""Mass properties written out: JSON, URDF and MJCF <inertial> blocks, the batch tool's CSV.

Each takes entries, one per object, built by the inertia feature from its stored results:
{"name": full name, "mode", "world_space", "values": inertia.as_arrays(...), "box_clamped",
"diagnostics", "frame": inertia.object_frame_inertial(...), "unit_scale": the scene's metres per
unit, and "object": the name of the object whose frame "frame" is in (None: the world, for a body
of several objects), "body_of": the objects of such a body}.

Every export says in which frame its numbers are (world, or an object's, by name) and in which
units: lengths in scene units, stated in metres from the scene's unit scale; the values are not
converted (they are the ones the panel shows), each export gives the factors to SI instead.
"""

import csv
import io
import json
from xml.sax.saxutils import quoteattr

import numpy as np

import rotkit

from . import inertia
from .inertia import plain


def frame_name(e) -> str:
    """The frame of an entry's center of mass, inertia and principal orientation, in words."""
    return "world" if e["world_space"] else f"object {e['name']!r} (its mesh coordinates: no transform or scale)"


def object_frame_name(e) -> str:
    """The frame of an entry's URDF/MJCF <inertial> (JSON object_frame), in words."""
    if e.get("object") is None and "object" in e:
        return "world"
    return f"object {e.get('object', e['name'])!r} (its origin and axes, without scale)"


def units(e) -> dict:
    """An entry's units: its numbers are in scene units (not converted) and the factors that make
    them SI, from the scene's unit scale s (metres per unit): lengths x s, areas x s^2, volumes x s^3,
    inertia x s^2; mass is kg when the density is kg per cubic (shell: square) scene unit."""
    s = float(e.get("unit_scale", 1.0))
    shell = e["mode"].upper() == "SHELL"
    per, power = ("square", 2) if shell else ("cubic", 3)
    density = float(e["values"]["density"])
    si = density / s**power
    return {
        "length": f"scene units, 1 unit = {s:g} m (the scene's unit scale; values not converted)",
        "metres_per_unit": s,
        "mass": f"kg (the density is mass per {per} scene unit, taken as kg)",
        "density": f"{density:g} kg per {per} scene unit = {si:.6g} kg/m^{power}",
        "density_per": "area" if shell else "volume",
        "density_si": plain(si),
        "to_si": {"length": plain(s), "area": plain(s**2), "volume": plain(s**3), "mass": 1.0,
                  "inertia": plain(s**2), "density": plain(1.0 / s**power)},
    }


def statement(e) -> str:
    """One line for the XML exports: the entry's frame and units."""
    u = units(e)
    si = " (SI as written)" if u["metres_per_unit"] == 1.0 else (
        f"; for SI multiply lengths by {u['to_si']['length']:g} and inertia by {u['to_si']['inertia']:g}")
    return (f"{e['name']}: frame {object_frame_name(e)}; lengths in {u['length']}{si}; mass in {u['mass']}; "
            f"density {u['density']}")


def export_json(entries) -> str:
    out = {}
    for e in entries:
        v = e["values"]
        pos, q, mass, moments = e["frame"]
        out[e["name"]] = {  # with ' [library]' for a linked object: names stay unique
            "mode": e["mode"].lower(),
            "space": "world" if e["world_space"] else "object",
            "frame": frame_name(e),  # of center_of_mass, inertia, principal_orientation_wxyz
            "units": units(e),
            "density": plain(v["density"]),
            "volume": plain(v["volume"]),
            "area": plain(v["area"]),
            "mass": mass,
            "center_of_mass": plain(v["center_of_mass"]),
            "inertia": plain(v["inertia"].reshape(3, 3)),
            "principal_moments": moments,
            "principal_orientation_wxyz": plain(v["principal_orientation"]),
            "box_size": plain(v["box_size"]),
            "box_clamped": e["box_clamped"],
            "diagnostics": e["diagnostics"],
            "object_frame": {"pos": pos, "quat_wxyz": q, "frame": object_frame_name(e)},
        }
        if e.get("body_of"):
            out[e["name"]]["body_of"] = list(e["body_of"])
    return json.dumps(out, indent=2)


def body_entry(name, body, mode, density, unit_scale=1.0) -> dict:
    """The entry of a body of several objects (core.bodies.Body, in world space): its <inertial> is in
    the world frame."""
    values = inertia.as_arrays(inertia.result_values(body, density))
    return {"name": name, "mode": mode, "world_space": True, "values": values, "box_clamped": body.box_clamped,
            "diagnostics": inertia.summary(body.diagnostics), "frame": inertia.object_frame_inertial(values, False),
            "object": None, "body_of": list(body.pieces), "unit_scale": unit_scale}


def _header(kind: str, entries) -> list[str]:
    """XML comments: what the file holds, in which frames and units (one line per entry)."""
    lines = [f"<!-- Rotation Toolkit: {kind} <inertial> blocks. Each is in the frame named below (pos/origin, "
             "orientation of the principal axes); the values are in the scene's units, not converted. -->"]
    return lines + [f"<!-- {_comment_safe(statement(e))} -->" for e in entries]


def _comment_safe(text: str) -> str:
    return text.replace("--", "- -")


def _f(x):
    """A number for URDF / MJCF: 10 significant digits; zero is 0, never -0."""
    return f"{plain(x):.10g}"


def export_urdf(entries) -> str:
    lines = ['<?xml version="1.0"?>', *_header("URDF", entries), '<robot name="rotation_toolkit_inertials">']
    for e in entries:
        pos, q, mass, moments = e["frame"]
        # URDF rpy: fixed-axis roll (x), pitch (y), yaw (z): R = Rz(yaw) Ry(pitch) Rx(roll),
        # which is Blender's 'XYZ' Euler order.
        rpy = rotkit.euler_from_quat(np.asarray(q), "XYZ")
        lines += [
            f"  <link name={quoteattr(e['name'])}>",
            "    <inertial>",
            f'      <origin xyz="{" ".join(map(_f, pos))}" rpy="{" ".join(map(_f, rpy))}"/>',
            f'      <mass value="{_f(mass)}"/>',
            f'      <inertia ixx="{_f(moments[0])}" ixy="0" ixz="0" iyy="{_f(moments[1])}" iyz="0" '
            f'izz="{_f(moments[2])}"/>',
            "    </inertial>",
            "  </link>",
        ]
    return "\n".join(lines + ["</robot>", ""])


def export_mjcf(entries) -> str:
    lines = [*_header("MJCF", entries), '<mujoco model="rotation_toolkit_inertials">', "  <worldbody>"]
    for e in entries:
        pos, q, mass, moments = e["frame"]
        lines += [
            f"    <body name={quoteattr(e['name'])}>",
            (
                f'      <inertial pos="{" ".join(map(_f, pos))}" quat="{" ".join(map(_f, q))}" mass="{_f(mass)}" '
                f'diaginertia="{" ".join(map(_f, moments))}"/>'
            ),  # MJCF quat is w-first, like rotkit
            "    </body>",
        ]
    return "\n".join(lines + ["  </worldbody>", "</mujoco>", ""])


EXPORTERS = {"JSON": (export_json, ".json"), "URDF": (export_urdf, ".urdf"), "MJCF": (export_mjcf, ".xml")}

CSV_COLUMNS = ["object", "mode", "mass", "volume", "area", "com_x", "com_y", "com_z", "I1", "I2", "I3",
               "q_w", "q_x", "q_y", "q_z", "box_x", "box_y", "box_z", "diagnostics", "error",
               "frame", "metres_per_unit", "density", "density_unit"]


def export_csv(per_object: dict, errors: dict, mode: str) -> str:
    """The batch tool's CSV: a row per measured object (per_object: export_json's objects, parsed) and
    per failure (errors: name -> reason, in `mode`)."""
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(CSV_COLUMNS)
    for name, d in per_object.items():
        u = d["units"]
        per = "square" if u["density_per"] == "area" else "cubic"
        w.writerow([name, d["mode"], d["mass"], d["volume"], d["area"], *d["center_of_mass"],
                    *d["principal_moments"], *d["principal_orientation_wxyz"], *d["box_size"],
                    d["diagnostics"], "", d["frame"], u["metres_per_unit"], d["density"],
                    f"kg per {per} scene unit"])
    for name, err in errors.items():
        w.writerow([name, mode.lower()] + [""] * (CSV_COLUMNS.index("error") - 2) + [err]
                   + [""] * (len(CSV_COLUMNS) - CSV_COLUMNS.index("error") - 1))
    return buf.getvalue()
