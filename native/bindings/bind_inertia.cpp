// Mass-property bindings: conversion and wiring only; the integration is in
// native/src/geometry/mass_properties.cpp.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/geometry/convex_hull.hpp"
#include "rotkit/geometry/mass_properties.hpp"
#include "rotkit/kept_memory.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::geometry;

// The Python exception of Code::unsuitable_mesh (and of any convex_hull failure): rotkit.MeshError, a
// ValueError.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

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

// The triangles of vertices taken without the finiteness check: a NaN among
// them is still named before any problem of the triangles. A uint64 index
// past INT64_MAX is named in the words of the core's range check.
IndexArray take_triangles_after(const Arg& vertices, py::handle obj, const char* fn) {
  const std::size_t nv = static_cast<std::size_t>(vertices.core[0]);
  try {
    return take_indices(obj, fn, "triangles", 3, nv, [&](std::size_t position, std::uint64_t value) {
      raise(fn, triangle_index_error(position, value, nv));
    });
  } catch (const py::error_already_set&) {
    require_all_finite(vertices, fn, "vertices");
    throw;
  } catch (const py::value_error&) {
    require_all_finite(vertices, fn, "vertices");
    throw;
  }
}

// A core error of mass_properties or mesh_diagnostics as the Python exception.
[[noreturn]] void raise_mesh_error(const char* fn, const Arg& vertices, const Status& s) {
  if (s.code() == Code::unsuitable_mesh) throw MeshError(std::string(fn) + ": " + s.message());
  if (s.code() == Code::non_finite) {
    require_all_finite(vertices, fn, "vertices");  // names it by its numpy index
    // (Found nothing: the array changed under us.)
    throw py::value_error(std::string(fn) + ": argument 'vertices': " + s.message());
  }
  raise(fn, s);
}

template <class Core>
auto on_triangles(const Arg& v, const IndexArray& t, Core&& core) {
  const std::size_t nv = static_cast<std::size_t>(v.core[0]);
  return without_gil([&] {
    return t.is32 ? core(v.data(), nv, t.data32(), t.rows) : core(v.data(), nv, t.data64(), t.rows);
  });
}

// An (n, 3) float64 array for loaded_vertices over memory kept from one call to the next (KeptMemory, up to
// 64 MiB), handed back when the array goes (the end of the call): fresh pages cost more than the widening
// itself, 3000 of them for 10^6 triangles' positions.
Array kept_points_array(std::size_t n) {
  static KeptMemory kept(std::size_t(64) << 20);
  auto* block = new KeptMemory::Block();
  try {
    *block = kept.take(n * 3 * sizeof(double));
  } catch (...) {
    delete block;
    throw;
  }
  py::capsule owner(block, [](void* p) {
    auto* b = static_cast<KeptMemory::Block*>(p);
    kept.give(*b);
    delete b;
  });
  return Array({static_cast<py::ssize_t>(n), py::ssize_t(3)},
               {static_cast<py::ssize_t>(3 * sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
               static_cast<double*>(block->data), owner);
}

// The vertices as the core takes them: float32 (n, 3) C-contiguous arrays (Blender's positions)
// widened here in one pass rather than through a numpy copy, and with a transform the points
// moved by it (load_points); otherwise the object itself.
py::object loaded_vertices(py::handle vertices_obj, py::handle transform_obj, const char* fn) {
  Arg m;
  const double* M = take_transform(transform_obj, fn, m);
  py::array f32 = py::isinstance<py::array>(vertices_obj) ? py::reinterpret_borrow<py::array>(vertices_obj)
                                                           : py::array();
  const bool is_f32 = f32 && f32.dtype().is(py::dtype::of<float>()) && f32.ndim() == 2 && f32.shape(1) == 3 &&
                      f32.shape(0) > 0 && (f32.flags() & py::array::c_style);
  if (!is_f32 && !M) return py::reinterpret_borrow<py::object>(vertices_obj);
  Arg v;
  const float* pf = nullptr;
  const double* pd = nullptr;
  std::size_t n = 0;
  if (is_f32) {
    pf = static_cast<const float*>(f32.data());
    n = static_cast<std::size_t>(f32.shape(0));
  } else {
    v = take_points(vertices_obj, fn, "vertices", " (one mesh)", false);
    pd = v.data();
    n = static_cast<std::size_t>(v.core[0]);
  }
  Array out = kept_points_array(n);
  double* dst = out.mutable_data();
  const Status st = without_gil([&] { return pf ? load_points(pf, n, M, dst) : load_points(pd, n, M, dst); });
  if (!st.ok()) throw py::value_error(std::string(fn) + ": argument 'transform': " + st.message());
  return std::move(out);
}

MassPropertiesPy mass_properties_py(ArrayLike vertices_arg, ArrayLike triangles_obj, double density,
                                    const std::string& mode_name, OptionalArrayLike transform_obj) {
  const char* fn = "mass_properties";
  const Result<MassMode> mode = parse_mass_mode(mode_name);
  if (!mode.ok())
    throw py::value_error(std::string(fn) + ": argument 'mode' must be 'exact', 'shell' or 'convex', got '" +
                          mode_name + "'");
  if (!check_density(density).ok())
    throw py::value_error(std::string(fn) + ": argument 'density' must be positive and finite, got " +
                          std::string(py::repr(py::float_(density))));
  const py::object vertices_obj = loaded_vertices(vertices_arg, transform_obj, fn);
  // Finiteness is checked by the core in a pass it makes anyway, and named
  // here on failure; also here before any complaint about the triangles.
  Arg v = take_points(vertices_obj, fn, "vertices", " (one mesh)", false);
  IndexArray t = take_triangles_after(v, triangles_obj, fn);
  if (t.rows == 0 && *mode != MassMode::convex) {
    require_all_finite(v, fn, "vertices");
    throw py::value_error(std::string(fn) + ": argument 'triangles' is empty (mode '" + mode_name +
                          "' needs triangles)");
  }
  const Result<MassProperties> props =
      on_triangles(v, t, [&](const double* V, std::size_t nv, const auto* T, std::size_t nt) {
        return mass_properties(V, nv, T, nt, density, *mode);
      });
  if (!props.ok()) raise_mesh_error(fn, v, props.status());
  const MassProperties& r = *props;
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

MeshDiagnostics mesh_diagnostics_py(ArrayLike vertices_obj, ArrayLike triangles_obj) {
  const char* fn = "mesh_diagnostics";
  Arg v = take_points(vertices_obj, fn, "vertices", " (one mesh)", false);
  IndexArray t = take_triangles_after(v, triangles_obj, fn);
  const Result<MeshDiagnostics> d =
      on_triangles(v, t, [](const double* V, std::size_t nv, const auto* T, std::size_t nt) {
        return mesh_diagnostics(V, nv, T, nt);
      });
  if (!d.ok()) raise_mesh_error(fn, v, d.status());
  return *d;
}

Int32Array convex_hull_py(ArrayLike points_obj) {
  const char* fn = "convex_hull";
  Arg p = take_points(points_obj, fn, "points", " (one mesh)");
  const Result<std::vector<std::int32_t>> hull =
      without_gil([&] { return convex_hull(p.data(), static_cast<std::size_t>(p.core[0])); });
  if (!hull.ok()) throw MeshError(std::string(fn) + ": " + hull.message());
  Int32Array out({static_cast<py::ssize_t>(hull->size() / 3), py::ssize_t(3)});
  std::copy(hull->begin(), hull->end(), out.mutable_data());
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

  // The instruction set of mass_properties' kernels on this CPU, chosen at run time: "sse2", "avx2" (with
  // FMA) or "avx512" (F, DQ, VL); ROTKIT_MASS_ISA=sse2 or avx2, read at import, caps the choice.
  m.attr("MASS_KERNEL_ISA") = std::string(mass_kernel_isa());
  m.def("mass_properties", &mass_properties_py, py::arg("vertices"), py::arg("triangles"),
        py::arg("density") = 1.0, py::arg("mode") = "exact", py::arg("transform") = py::none(),
        R"doc(Mass properties of a triangle mesh, integrated exactly (divergence theorem).

Integrates about the bounding-box center with compensated sums. A closed mesh
whose normals all point inwards is integrated flipped and reported in
diagnostics.inverted.

Parameters
----------
vertices : (V, 3) array_like
    Positions, V >= 1. float32 (C-contiguous) is widened to float64 inside,
    in one pass, with no numpy copy (Blender's positions).
triangles : (T, 3) array_like of int
    Vertex indices (int32 and int64 used in place); may be empty in 'convex'
    mode.
density : float
    Mass per volume (per area in 'shell' mode), > 0.
mode : str
    'exact' (closed, consistently oriented solid), 'shell' (uniform thin
    surface) or 'convex' (solid convex hull of all vertices).
transform : (4, 4) array_like, optional
    A row-major affine matrix (last row 0 0 0 1, e.g. an object's world
    matrix): the mesh measured is the vertices moved by it (p' = M p),
    applied in the same pass as the widening. The triangles are taken as
    given (a mirroring transform turns their winding inside out).

Returns
-------
MassProperties
    volume, area, mass, center_of_mass (3,), inertia (3, 3) about the center
    of mass, principal_moments (3,) descending, principal_orientation (4,)
    [w, x, y, z], box_size (3,), box_center (3,), box_clamped, diagnostics.

Raises
------
MeshError
    (a ValueError) When the mode does not fit the mesh (open, misoriented,
    non-manifold, zero volume), naming the problem.
ValueError
    For wrong shapes, NaN/inf, indices out of range, empty input or a bad
    density/mode.)doc");

  m.def("mesh_diagnostics", &mesh_diagnostics_py, py::arg("vertices"), py::arg("triangles"),
        R"doc(The checks mass_properties runs, alone.

Closed, consistently oriented, inverted, boundary / non-manifold / misoriented
edge counts, degenerate triangles, signed volume.

Parameters
----------
vertices : (V, 3) array_like
    Positions, V >= 1.
triangles : (T, 3) array_like of int
    Vertex indices.

Returns
-------
MeshDiagnostics)doc");

  m.def("convex_hull", &convex_hull_py, py::arg("points"),
        R"doc(Convex hull of points by Quickhull.

Closed and consistently oriented; coplanar facets come out triangulated.

Parameters
----------
points : (n, 3) array_like
    Positions.

Returns
-------
triangles : (h, 3) ndarray of int32
    Outward-oriented triangles indexing points.

Raises
------
MeshError
    For fewer than 4 points, or coincident, collinear or coplanar ones.)doc");
}

}  // namespace rotkit::bind
