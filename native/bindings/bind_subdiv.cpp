// Subdivision bindings: conversion and wiring only.
#include <string>
#include <vector>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/subdiv/limit.hpp"
#include "rotkit/subdiv/refine.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::subdiv;

// A cage from the three arrays; the arrays keep the data alive.
struct CageArgs {
  Arg vertices;
  IntArray sizes, indices;
  IntArray crease_edges;
  std::vector<float> crease_sharpness;
  PolyMesh mesh() const {
    PolyMesh m;
    if (!crease_sharpness.empty()) {
      m.crease_edges = crease_edges.data();
      m.crease_sharpness = crease_sharpness.data();
      m.num_creases = crease_sharpness.size();
    }
    m.vertices = vertices.data();
    m.num_vertices = static_cast<std::size_t>(vertices.core[0]);
    m.face_sizes = sizes.data();
    m.num_faces = static_cast<std::size_t>(sizes.size());
    m.face_indices = indices.data();
    m.num_indices = static_cast<std::size_t>(indices.size());
    return m;
  }
};

CageArgs take_cage(const char* fn, ArrayLike vertices_obj, ArrayLike sizes_obj, ArrayLike indices_obj) {
  CageArgs c;
  c.vertices = take(vertices_obj, fn, "vertices", {-1, 3});
  if (!c.vertices.batch.empty())
    throw py::value_error(std::string(fn) + ": argument 'vertices' must have shape (n, 3)");
  c.sizes = take_ints(sizes_obj, fn, "face_sizes");
  c.indices = take_ints(indices_obj, fn, "face_indices");
  return c;
}

Array copy_rows(const std::vector<double>& v, py::ssize_t width) {
  Array a({static_cast<py::ssize_t>(v.size()) / width, width});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::typing::Dict<py::str, Int32OrFloat64Array> limit_surface_frames_py(ArrayLike vertices_obj,
                                                                       ArrayLike sizes_obj,
                                                                       ArrayLike indices_obj, int density,
                                                                       int approx_level) {
  const char* fn = "limit_surface_frames";
  const CageArgs cage = take_cage(fn, vertices_obj, sizes_obj, indices_obj);
  const LimitFrames fr = value_or_raise(fn, without_gil([&]() -> Result<LimitFrames> {
                                          const Result<LimitSurface> surface =
                                              LimitSurface::create(cage.mesh(), approx_level);
                                          if (!surface.ok()) return surface.status();
                                          return surface->grid_frames(density);
                                        }));
  Int32Array faces(static_cast<py::ssize_t>(fr.faces.size()));
  std::copy(fr.faces.begin(), fr.faces.end(), faces.mutable_data());
  py::typing::Dict<py::str, Int32OrFloat64Array> out;
  out["faces"] = faces;
  out["uv"] = copy_rows(fr.uv, 2);
  out["positions"] = copy_rows(fr.positions, 3);
  out["du"] = copy_rows(fr.du, 3);
  out["dv"] = copy_rows(fr.dv, 3);
  out["normals"] = copy_rows(fr.normals, 3);
  return out;
}

py::typing::Tuple<Array, Array, Array> limit_surface_evaluate_py(ArrayLike vertices_obj, ArrayLike sizes_obj,
                                                                 ArrayLike indices_obj, ArrayLike faces_obj,
                                                                 ArrayLike uv_obj, int approx_level) {
  const char* fn = "limit_surface_evaluate";
  const CageArgs cage = take_cage(fn, vertices_obj, sizes_obj, indices_obj);
  IntArray faces = take_ints(faces_obj, fn, "faces");
  Arg uv = take(uv_obj, fn, "uv", {-1, 2});
  if (!uv.batch.empty() || uv.core[0] != faces.size())
    throw py::value_error(std::string(fn) + ": argument 'uv' must have shape (" + std::to_string(faces.size()) +
                          ", 2) to match 'faces'");
  const py::ssize_t n = faces.size();
  Array P({n, py::ssize_t(3)}), Du({n, py::ssize_t(3)}), Dv({n, py::ssize_t(3)});
  double *p = P.mutable_data(), *du = Du.mutable_data(), *dv = Dv.mutable_data();
  const int* f = faces.data();
  raise_if_error(fn, without_gil([&] {
                   const Result<LimitSurface> s = LimitSurface::create(cage.mesh(), approx_level);
                   if (!s.ok()) return s.status();
                   for (py::ssize_t i = 0; i < n; ++i) {
                     Status at = s->evaluate(f[i], uv.data()[2 * i], uv.data()[2 * i + 1], p + 3 * i,
                                             du + 3 * i, dv + 3 * i);
                     if (!at.ok()) return at;
                   }
                   return Status();
                 }));
  return py::make_tuple(P, Du, Dv);
}

// Optional creases: crease_edges (C, 2) vertex pairs and crease (C,) Blender crease values 0..1.
void take_creases(const char* fn, CageArgs& c, OptionalArrayLike edges_obj, OptionalArrayLike crease_obj) {
  if (edges_obj.is_none() && crease_obj.is_none()) return;
  if (edges_obj.is_none() || crease_obj.is_none())
    throw py::value_error(std::string(fn) + ": give both 'crease_edges' and 'creases', or neither");
  // Through take_ints: an int64 index past the int range would wrap into a valid-looking one.
  c.crease_edges = take_ints(edges_obj, fn, "crease_edges", 2);
  const py::ssize_t num = c.crease_edges.shape(0);
  Arg w = take(crease_obj, fn, "creases", {-1});
  if (!w.batch.empty() || w.core[0] != num)
    throw py::value_error(std::string(fn) + ": argument 'creases' must have shape (" + std::to_string(num) +
                          ",) to match 'crease_edges'");
  c.crease_sharpness = value_or_raise(fn, sharpness_from_creases(w.data(), static_cast<std::size_t>(num)));
}

py::typing::Tuple<Array, Int32Array> subdivide_py(ArrayLike vertices_obj, ArrayLike sizes_obj,
                                                  ArrayLike indices_obj, int level,
                                                  OptionalArrayLike crease_edges_obj,
                                                  OptionalArrayLike creases_obj, bool limit) {
  const char* fn = "subdivide";
  CageArgs cage = take_cage(fn, vertices_obj, sizes_obj, indices_obj);
  take_creases(fn, cage, crease_edges_obj, creases_obj);
  const PolyMesh mesh = cage.mesh();
  const QuadMesh out = value_or_raise(fn, without_gil([&] { return subdivide_uniform(mesh, level, limit); }));
  const py::ssize_t nv = static_cast<py::ssize_t>(out.vertices.size() / 3);
  const py::ssize_t nq = static_cast<py::ssize_t>(out.quads.size() / 4);
  Array verts({nv, py::ssize_t(3)});
  std::copy(out.vertices.begin(), out.vertices.end(), verts.mutable_data());
  Int32Array quads({nq, py::ssize_t(4)});
  std::copy(out.quads.begin(), out.quads.end(), quads.mutable_data());
  return py::make_tuple(verts, quads);
}

}  // namespace

void bind_subdiv(py::module_& m) {
  m.def("subdivide", &subdivide_py, py::arg("vertices"), py::arg("face_sizes"), py::arg("face_indices"),
        py::arg("level"), py::arg("crease_edges") = py::none(), py::arg("creases") = py::none(),
        py::arg("limit") = false,
        R"doc(Uniform Catmull-Clark subdivision (OpenSubdiv).

Boundaries interpolate edges, like Blender's Subdivision Surface modifier with
Boundary Smooth = All. Next to semi-sharp creases (0 < c < 1) the limit is
taken past the level where they have decayed (refining internally to level
ceil(10 c^2) + 1, as long as that stays within level 8 and 2^20 faces), and
then matches the modifier at any level; past that budget, points next to those
creases stay slightly off the surface. Two differences from the modifier: at a
boundary corner that belongs to one face only, the modifier's limit point is
off the surface by ~1e-3 of the mesh size (ours is on it), and vertex creases
are not taken. Vertices are in OpenSubdiv's order (not Blender's): compare
positions, not indices.

Parameters
----------
vertices : (n, 3) array_like
    Cage positions.
face_sizes : (f,) array_like of int
    Corners per face (>= 3).
face_indices : (sum(face_sizes),) array_like of int
    Vertex indices, faces in order (Blender's polygon loop layout).
level : int
    0..8. 0 returns the cage's own faces, so every face must be a quad
    (ValueError otherwise; with limit its points are moved onto the limit
    surface).
crease_edges : (c, 2) array_like of int, optional
    Vertex pairs of creased edges.
creases : (c,) array_like, optional
    Their Blender crease values 0..1 (the "crease_edge" attribute; sharpness
    = 10 c^2 as in Blender).
limit : bool
    Move the last level's vertices onto the limit surface (the modifier's Use
    Limit Surface, on by default): a watertight mesh whose vertices lie on the
    limit surface.

Returns
-------
vertices : (m, 3) ndarray of float64
quads : (q, 4) ndarray of int32

Raises
------
ValueError
    For bad topology or input.)doc");
  m.def("limit_surface_frames", &limit_surface_frames_py, py::arg("vertices"), py::arg("face_sizes"),
        py::arg("face_indices"), py::arg("density") = 2, py::arg("approx_level") = kDefaultLimitApproxLevel,
        R"doc(Frames on the Catmull-Clark limit surface (OpenSubdiv Bfr).

Each quad gets a density x density grid of samples at cell centers of its
(u, v) in [0, 1]^2, each other n-gon the same grid on each of its n quad
sub-faces. Holes and faces without a limit surface get no samples.

Parameters
----------
vertices, face_sizes, face_indices : array_like
    The cage, as for subdivide.
density : int
    1..64.
approx_level : int
    1..10, adaptive depth near irregular vertices (3 = Blender's default
    quality).

Returns
-------
dict of str to ndarray
    S samples, faces in order: faces (S,) int32, uv (S, 2) OpenSubdiv face
    parameters, positions (S, 3), du (S, 3) dP/du, dv (S, 3) dP/dv, normals
    (S, 3) unit(du x dv) (zero where degenerate), float64.

Raises
------
ValueError
    For bad topology or input.)doc");
  m.def("limit_surface_evaluate", &limit_surface_evaluate_py, py::arg("vertices"), py::arg("face_sizes"),
        py::arg("face_indices"), py::arg("faces"), py::arg("uv"),
        py::arg("approx_level") = kDefaultLimitApproxLevel,
        R"doc(Limit surface position and first derivatives at given face parameters.

Parameters
----------
vertices, face_sizes, face_indices : array_like
    The cage, as for subdivide.
faces : (S,) array_like of int
    Face indices.
uv : (S, 2) array_like
    OpenSubdiv face parameters (as limit_surface_frames returns).
approx_level : int
    As for limit_surface_frames.

Returns
-------
positions : (S, 3) ndarray of float64
du : (S, 3) ndarray of float64
    dP/du.
dv : (S, 3) ndarray of float64
    dP/dv.

Raises
------
ValueError
    For a face out of range or without a limit surface.)doc");
  m.attr("OPENSUBDIV_VERSION") = opensubdiv_version();
}

}  // namespace rotkit::bind
