"""Mass properties written out: JSON, URDF and MJCF <inertial> blocks, the batch tool's CSV.

Each takes entries, one per object, built by the inertia feature from its stored results:
{"name": full name, "mode", "world_space", "values": inertia.as_arrays(...), "box_clamped",
"diagnostics", "frame": inertia.object_frame_inertial(...)}.
"""

import csv
import io
import json
from xml.sax.saxutils import quoteattr

import numpy as np

import rotkit

from .inertia import plain


def export_json(entries) -> str:
    out = {}
    for e in entries:
        v = e["values"]
        pos, q, mass, moments = e["frame"]
        out[e["name"]] = {  # with ' [library]' for a linked object: names stay unique
            "mode": e["mode"].lower(),
            "space": "world" if e["world_space"] else "object",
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
            "object_frame": {"pos": pos, "quat_wxyz": q},
        }
    return json.dumps(out, indent=2)


def _f(x):
    """A number for URDF / MJCF: 10 significant digits; zero is 0, never -0."""
    return f"{plain(x):.10g}"


def export_urdf(entries) -> str:
    lines = ['<?xml version="1.0"?>', '<robot name="rotation_toolkit_inertials">']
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
    lines = ['<mujoco model="rotation_toolkit_inertials">', "  <worldbody>"]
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
               "q_w", "q_x", "q_y", "q_z", "box_x", "box_y", "box_z", "diagnostics", "error"]


def export_csv(per_object: dict, errors: dict, mode: str) -> str:
    """The batch tool's CSV: a row per measured object (per_object: export_json's objects, parsed) and
    per failure (errors: name -> reason, in `mode`)."""
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(CSV_COLUMNS)
    for name, d in per_object.items():
        w.writerow([name, d["mode"], d["mass"], d["volume"], d["area"], *d["center_of_mass"],
                    *d["principal_moments"], *d["principal_orientation_wxyz"], *d["box_size"],
                    d["diagnostics"], ""])
    for name, err in errors.items():
        w.writerow([name, mode.lower()] + [""] * (len(CSV_COLUMNS) - 3) + [err])
    return buf.getvalue()
