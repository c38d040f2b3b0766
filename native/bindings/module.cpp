#include "bind.hpp"

PYBIND11_MODULE(_native, m) {
  m.doc() =
      "Rotation Toolkit native core. Quaternions are [w, x, y, z], dual quaternions "
      "[rw, rx, ry, rz, dw, dx, dy, dz], matrices row-major; see docs/conventions.md.";
  rotkit::bind::bind_math(m);
  rotkit::bind::bind_quat(m);
  rotkit::bind::bind_interp(m);
  rotkit::bind::bind_arc(m);
  rotkit::bind::bind_euler(m);
  rotkit::bind::bind_dualquat(m);
  rotkit::bind::bind_screw(m);
  rotkit::bind::bind_geometry(m);
  rotkit::bind::bind_subdiv(m);
  rotkit::bind::bind_anim(m);
  rotkit::bind::bind_sequence(m);
  rotkit::bind::bind_overlay(m);
  rotkit::bind::bind_inertia(m);
  rotkit::bind::bind_qtangent(m);
  rotkit::bind::bind_spin(m);
  rotkit::bind::bind_orientation_map(m);
}
