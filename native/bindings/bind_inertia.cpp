// Mass-property bindings: conversion and wiring only; the integration is in
// native/src/geometry/mass_properties.cpp.
#include <cstdint>
#include <string>

#include "array.hpp"
#include "bind.hpp"
#include "rotkit/geometry/convex_hull.hpp"
#include "rotkit/geometry/mass_properties.hpp"

namespace rotkit::bind {

namespace {

struct MassPropertiesPy {
  std::string mode;
  double volume = 0.0, area = 0.0, mass = 0.0;
  Array center_of_mass, inertia, principal_moments, principal_orientation, box_size, box_center;
  bool box_clamped = false;
  std::size_t hull_triangles = 0;
  MeshDiagnostics diagnostics;
};

Array vec_out(const vec3& v) {
  Array a = make_out({}, {3});
  vec3_to(v, a.mutable_data());
  return a;
}

Shape shape_of(const py::array& a) { return Shape(a.shape(), a.shape() + a.ndim()); }

// Vertices: (V, 3) real, at least one; finite unless the core checks that itself.
Arg take_vertices(py::handle obj, const char* fn, const char* name, bool require_finite = true) {
  // One mesh, no batch: say (n, 3) for any wrong shape (take() would say (..., n, 3)).
  if (!obj.is_none()) {
    py::array probe = py::array::ensure(obj);
    if (probe && probe.size() > 0 && !(probe.ndim() == 2 && probe.shape(1) == 3))
      throw py::value_error(std::string(fn) + ": argument '" + name + "' must have shape (n, 3) (one mesh), got " +
                            shape_str(shape_of(probe)));
  }
  Arg v = take(obj, fn, name, {-1, 3}, require_finite);
  if (!v.batch.empty())
    throw py::value_error(std::string(fn) + ": argument '" + name + "' must have shape (n, 3), got " +
                          shape_str(shape_of(v.array)));
  if (v.core[0] == 0) throw py::value_error(std::string(fn) + ": argument '" + name + "' is empty (shape (0, 3))");
  return v;
}

// Triangles: (T, 3) integers. int32 and int64 C-contiguous arrays are used in
// place; other integer types are converted once to int64.
struct Triangles {
  py::array array;
  bool is32 = false;
  std::size_t count = 0;
};

// uint64 indices above INT64_MAX would read as negative int64 (2**64 - 1 as -1):
// the first index out of range for nv vertices is named here when it is one of
// those, in the words of the core's check (which names it otherwise).
void require_uint64_indices_fit(const py::array& any, std::size_t nv, const char* fn) {
  const auto u = py::array_t<std::uint64_t, py::array::c_style | py::array::forcecast>::ensure(any);
  const std::uint64_t* p = u.data();
  for (py::ssize_t i = 0; i < u.size(); ++i)
    if (p[i] >= nv) {
      if (p[i] <= static_cast<std::uint64_t>(INT64_MAX)) return;
      throw py::value_error(std::string(fn) + ": triangle " + std::to_string(i / 3) + " has vertex index " +
                            std::to_string(p[i]) + " (corner " + std::to_string(i % 3) + "), out of range for " +
                            std::to_string(nv) + " vertices");
    }
}

Triangles take_triangles(py::handle obj, const char* fn, std::size_t nv) {
  if (obj.is_none()) throw py::value_error(std::string(fn) + ": argument 'triangles' is None; expected shape (n, 3)");
  py::array any = py::array::ensure(obj);
  if (!any) throw py::value_error(std::string(fn) + ": argument 'triangles' is not convertible to an array");
  const char kind = any.dtype().kind();
  // An empty list arrives as float64: allow it as "no triangles".
  if (kind != 'i' && kind != 'u' && !(any.size() == 0))
    throw py::value_error(std::string(fn) + ": argument 'triangles' must be an integer array, got dtype " +
                          std::string(py::str(any.dtype())));
  const Shape s = shape_of(any);
  if (!(s.size() == 2 && s[1] == 3) && !(any.size() == 0))
    throw py::value_error(std::string(fn) + ": argument 'triangles' must have shape (n, 3), got " + shape_str(s));
  Triangles t;
  t.count = any.size() / 3;
  if (any.dtype().is(py::dtype::of<std::int32_t>())) {
    t.array = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>::ensure(any);
    t.is32 = true;
  } else {
    if (kind == 'u' && any.itemsize() >= 8) require_uint64_indices_fit(any, nv, fn);
    t.array = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(any);
  }
  if (!t.array)  // (ensure() cleared numpy's error)
    throw py::value_error(std::string(fn) + ": argument 'triangles' (dtype " + std::string(py::str(any.dtype())) +
                          ") could not be read as int64");
  return t;
}

// The triangles of vertices taken without the finiteness check: a NaN among
// them is still named before any problem of the triangles.
Triangles take_triangles_after(const Arg& vertices, py::handle obj, const char* fn) {
  try {
    return take_triangles(obj, fn, static_cast<std::size_t>(vertices.core[0]));
  } catch (const py::error_already_set&) {
    require_all_finite(vertices, fn, "vertices");
    throw;
  } catch (const py::value_error&) {
    require_all_finite(vertices, fn, "vertices");
    throw;
  }
}

MassMode parse_mode(const std::string& mode, const char* fn) {
  if (mode == "exact") return MassMode::exact;
  if (mode == "shell") return MassMode::shell;
  if (mode == "convex") return MassMode::convex;
  throw py::value_error(std::string(fn) + ": argument 'mode' must be 'exact', 'shell' or 'convex', got '" + mode + "'");
}

MassPropertiesPy mass_properties_py(py::handle vertices_obj, py::handle triangles_obj, double density,
                                    const std::string& mode_name) {
  const char* fn = "mass_properties";
  const MassMode mode = parse_mode(mode_name, fn);
  if (!(density > 0.0) || !std::isfinite(density))
    throw py::value_error(std::string(fn) + ": argument 'density' must be positive and finite, got " +
                          std::string(py::repr(py::float_(density))));
  // Finiteness is checked by the core in a pass it makes anyway, and named
  // here on failure; also here before any complaint about the triangles.
  Arg v = take_vertices(vertices_obj, fn, "vertices", false);
  Triangles t = take_triangles_after(v, triangles_obj, fn);
  if (t.count == 0 && mode != MassMode::convex) {
    require_all_finite(v, fn, "vertices");
    throw py::value_error(std::string(fn) + ": argument 'triangles' is empty (mode '" + mode_name +
                          "' needs triangles)");
  }
  const std::size_t nv = static_cast<std::size_t>(v.core[0]);
  MassProperties r;
  try {
    py::gil_scoped_release nogil;
    if (t.is32)
      r = mass_properties(v.data(), nv, static_cast<const std::int32_t*>(t.array.data()), t.count, density, mode);
    else
      r = mass_properties(v.data(), nv, static_cast<const std::int64_t*>(t.array.data()), t.count, density, mode);
  } catch (const MeshError& e) {
    throw MeshError(std::string(fn) + ": " + e.what());
  } catch (const NonFiniteError& e) {
    require_all_finite(v, fn, "vertices");
    // (Found nothing: the array changed under us.)
    throw py::value_error(std::string(fn) + ": argument 'vertices': " + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string(fn) + ": " + e.what());
  }
  MassPropertiesPy out;
  out.mode = mass_mode_name(r.mode);
  out.volume = r.volume;
  out.area = r.area;
  out.mass = r.mass;
  out.center_of_mass = vec_out(r.center_of_mass);
  out.inertia = make_out({}, {3, 3});
  mat3_to_rowmajor(r.inertia, out.inertia.mutable_data());
  out.principal_moments = vec_out(r.principal_moments);
  out.principal_orientation = make_out({}, {4});
  quat_to_wxyz(r.principal_orientation, out.principal_orientation.mutable_data());
  out.box_size = vec_out(r.box_size);
  out.box_center = vec_out(r.box_center);
  out.box_clamped = r.box_clamped;
  out.hull_triangles = r.hull_triangles;
  out.diagnostics = r.diagnostics;
  return out;
}

MeshDiagnostics mesh_diagnostics_py(py::handle vertices_obj, py::handle triangles_obj) {
  const char* fn = "mesh_diagnostics";
  Arg v = take_vertices(vertices_obj, fn, "vertices", false);
  Triangles t = take_triangles_after(v, triangles_obj, fn);
  const std::size_t nv = static_cast<std::size_t>(v.core[0]);
  try {
    py::gil_scoped_release nogil;
    if (t.is32) return mesh_diagnostics(v.data(), nv, static_cast<const std::int32_t*>(t.array.data()), t.count);
    return mesh_diagnostics(v.data(), nv, static_cast<const std::int64_t*>(t.array.data()), t.count);
  } catch (const NonFiniteError& e) {
    require_all_finite(v, fn, "vertices");
    // (Found nothing: the array changed under us.)
    throw py::value_error(std::string(fn) + ": argument 'vertices': " + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string(fn) + ": " + e.what());
  }
}

py::array_t<std::int32_t> convex_hull_py(py::handle points_obj) {
  const char* fn = "convex_hull";
  Arg p = take_vertices(points_obj, fn, "points");
  std::vector<std::int32_t> hull;
  try {
    py::gil_scoped_release nogil;
    hull = convex_hull(p.data(), static_cast<std::size_t>(p.core[0]));
  } catch (const std::invalid_argument& e) {
    throw MeshError(std::string(fn) + ": " + e.what());
  }
  py::array_t<std::int32_t> out({static_cast<py::ssize_t>(hull.size() / 3), py::ssize_t(3)});
  std::copy(hull.begin(), hull.end(), out.mutable_data());
  return out;
}

}  // namespace

void bind_inertia(py::module_& m) {
  py::register_exception<MeshError>(m, "MeshError", PyExc_ValueError);

  py::class_<MeshDiagnostics>(m, "MeshDiagnostics", "Topology and geometry checks of a triangle mesh.")
      .def_readonly("num_vertices", &MeshDiagnostics::num_vertices, "#V")
      .def_readonly("num_triangles", &MeshDiagnostics::num_triangles, "#T")
      .def_readonly("degenerate_triangles", &MeshDiagnostics::degenerate_triangles,
                    "triangles with a repeated index or |e1 x e2| <= 1e-12 |e1||e2|")
      .def_readonly("boundary_edges", &MeshDiagnostics::boundary_edges, "edges used by one triangle only")
      .def_readonly("nonmanifold_edges", &MeshDiagnostics::nonmanifold_edges, "edges used by three or more triangles")
      .def_readonly("misoriented_edges", &MeshDiagnostics::misoriented_edges,
                    "edges used twice in the same direction")
      .def_readonly("closed", &MeshDiagnostics::closed, "every edge used exactly twice, in opposite directions")
      .def_readonly("consistently_oriented", &MeshDiagnostics::consistently_oriented,
                    "manifold and no edge used twice in the same direction")
      .def_readonly("inverted", &MeshDiagnostics::inverted, "closed and consistent but the total signed volume is negative (inside out)")
      .def_readonly("signed_volume", &MeshDiagnostics::signed_volume,
                    "divergence-theorem volume with the triangles as oriented")
      .def("__repr__", [](const MeshDiagnostics& d) {
        return "MeshDiagnostics(closed=" + std::string(d.closed ? "True" : "False") +
               ", consistently_oriented=" + (d.consistently_oriented ? "True" : "False") +
               ", inverted=" + (d.inverted ? "True" : "False") +
               ", boundary_edges=" + std::to_string(d.boundary_edges) +
               ", nonmanifold_edges=" + std::to_string(d.nonmanifold_edges) +
               ", misoriented_edges=" + std::to_string(d.misoriented_edges) +
               ", degenerate_triangles=" + std::to_string(d.degenerate_triangles) + ")";
      });

  py::class_<MassPropertiesPy>(m, "MassProperties",
                               "Result of mass_properties: mass, center of mass, inertia, principal frame, box.")
      .def_readonly("mode", &MassPropertiesPy::mode, "'exact', 'shell' or 'convex'")
      .def_readonly("volume", &MassPropertiesPy::volume,
                    "solid volume (convex: of the hull); shell: enclosed volume if closed, else nan")
      .def_readonly("area", &MassPropertiesPy::area, "surface area (convex: of the hull)")
      .def_readonly("mass", &MassPropertiesPy::mass, "density * volume (shell: density * area)")
      .def_readonly("center_of_mass", &MassPropertiesPy::center_of_mass, "(3,) in the vertices' coordinates")
      .def_readonly("inertia", &MassPropertiesPy::inertia,
                    "(3, 3) row-major inertia tensor about the center of mass: integral of (|r|^2 E - r r^T) dm")
      .def_readonly("principal_moments", &MassPropertiesPy::principal_moments,
                    "(3,) eigenvalues of inertia, descending")
      .def_readonly("principal_orientation", &MassPropertiesPy::principal_orientation,
                    "(4,) [w, x, y, z], w >= 0: columns of R are the axes of principal_moments")
      .def_readonly("box_size", &MassPropertiesPy::box_size,
                    "(3,) full sides of the solid box with the same mass and moments, along the principal axes: "
                    "s_i^2 = 6/m (I_j + I_k - I_i)")
      .def_readonly("box_center", &MassPropertiesPy::box_center, "(3,) the box's center (= center_of_mass)")
      .def_readonly("box_clamped", &MassPropertiesPy::box_clamped,
                    "True if some s_i^2 was negative (no solid box has these moments) and was set to 0")
      .def_readonly("hull_triangles", &MassPropertiesPy::hull_triangles, "convex mode: triangles of the hull")
      .def_readonly("diagnostics", &MassPropertiesPy::diagnostics, "MeshDiagnostics of the input triangles")
      .def("__repr__", [](const MassPropertiesPy& p) {
        return "MassProperties(mode='" + p.mode + "', mass=" + std::string(py::repr(py::float_(p.mass))) +
               ", center_of_mass=" + std::string(py::repr(p.center_of_mass)) +
               ", principal_moments=" + std::string(py::repr(p.principal_moments)) + ")";
      });

  m.def("mass_properties", &mass_properties_py, py::arg("vertices"), py::arg("triangles"), py::arg("density") = 1.0,
        py::arg("mode") = "exact",
        R"doc(Mass properties of a triangle mesh, integrated exactly (divergence theorem).

vertices: (V, 3) positions; triangles: (T, 3) integer vertex indices (int32 and
int64 used in place); density: mass per volume (per area in 'shell' mode), > 0;
mode: 'exact' (closed, consistently oriented solid), 'shell' (uniform thin
surface) or 'convex' (solid convex hull of all vertices; triangles may be empty).
Integrates about the bounding-box center with compensated sums. A closed mesh
whose normals all point inwards is integrated flipped and reported in
diagnostics.inverted. Returns MassProperties (volume, area, mass,
center_of_mass (3,), inertia (3, 3) about the center of mass, principal_moments
(3,) descending, principal_orientation (4,) [w, x, y, z], box_size (3,),
box_center (3,), box_clamped, diagnostics). Raises MeshError (a ValueError) when
the mode does not fit the mesh (open, misoriented, non-manifold, zero volume),
naming the problem; ValueError for wrong shapes, NaN/inf, indices out of range,
empty input or a bad density/mode.)doc");

  m.def("mesh_diagnostics", &mesh_diagnostics_py, py::arg("vertices"), py::arg("triangles"),
        R"doc(The checks mass_properties runs, alone: closed, consistently oriented, inverted,
boundary / non-manifold / misoriented edge counts, degenerate triangles, signed volume.
vertices (V, 3), triangles (T, 3) integers. Returns MeshDiagnostics.)doc");

  m.def("convex_hull", &convex_hull_py, py::arg("points"),
        R"doc(Convex hull of (n, 3) points by Quickhull: (h, 3) int32 outward-oriented triangles
indexing points, closed and consistently oriented (coplanar facets come out
triangulated). Raises MeshError for coincident, collinear or coplanar points.)doc");
}

}  // namespace rotkit::bind
