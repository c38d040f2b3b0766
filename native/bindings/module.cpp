#include "bind.hpp"

PYBIND11_MODULE(_native, m) {
  m.doc() =
      "Rotation Toolkit native core. Quaternions are [w, x, y, z], dual quaternions "
      "[rw, rx, ry, rz, dw, dx, dy, dz], matrices row-major; see docs/conventions.md.";
  rotkit::bind::bind_math(m);
  rotkit::bind::bind_geometry(m);
  rotkit::bind::bind_subdiv(m);
  rotkit::bind::bind_inertia(m);
}
