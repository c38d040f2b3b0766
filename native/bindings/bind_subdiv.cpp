// Subdivision bindings: conversion and wiring only.
#include <stdexcept>
#include <string>

#include "array.hpp"
#include "bind.hpp"
#include "rotkit/subdiv/refine.hpp"

namespace rotkit::bind {

namespace {

using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

IntArray take_int(py::handle obj, const char* fn, const char* name) {
  py::array any = py::array::ensure(obj);
  if (!any || (any.dtype().kind() != 'i' && any.dtype().kind() != 'u') || any.ndim() != 1)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' must be a 1-D integer array");
  return IntArray::ensure(any);
}

py::tuple subdivide_py(py::handle vertices_obj, py::handle sizes_obj, py::handle indices_obj, int level) {
  const char* fn = "subdivide";
  Arg v = take(vertices_obj, fn, "vertices", {-1, 3});
  if (!v.batch.empty()) throw py::value_error(std::string(fn) + ": argument 'vertices' must have shape (n, 3)");
  IntArray sizes = take_int(sizes_obj, fn, "face_sizes");
  IntArray idx = take_int(indices_obj, fn, "face_indices");
  PolyMesh mesh;
  mesh.vertices = v.data();
  mesh.num_vertices = static_cast<std::size_t>(v.core[0]);
  mesh.face_sizes = sizes.data();
  mesh.num_faces = static_cast<std::size_t>(sizes.size());
  mesh.face_indices = idx.data();
  mesh.num_indices = static_cast<std::size_t>(idx.size());
  QuadMesh out;
  try {
    py::gil_scoped_release nogil;
    out = subdivide_uniform(mesh, level);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string(fn) + ": " + e.what());
  }
  const py::ssize_t nv = static_cast<py::ssize_t>(out.vertices.size() / 3);
  const py::ssize_t nq = static_cast<py::ssize_t>(out.quads.size() / 4);
  Array verts({nv, py::ssize_t(3)});
  std::copy(out.vertices.begin(), out.vertices.end(), verts.mutable_data());
  py::array_t<int> quads({nq, py::ssize_t(4)});
  std::copy(out.quads.begin(), out.quads.end(), quads.mutable_data());
  return py::make_tuple(verts, quads);
}

}  // namespace

void bind_subdiv(py::module_& m) {
  m.def("subdivide", &subdivide_py, py::arg("vertices"), py::arg("face_sizes"), py::arg("face_indices"),
        py::arg("level"),
        R"doc(Uniform Catmull-Clark subdivision (OpenSubdiv).

vertices: (n, 3) cage positions; face_sizes: (f,) corners per face (>= 3);
face_indices: (sum(face_sizes),) vertex indices, faces in order (Blender's
polygon loop layout); level: 0..8. Boundaries interpolate edges, like Blender's
Subdivision Surface modifier with Boundary Smooth = All. Returns (vertices (m, 3)
float64, quads (q, 4) int32). Raises ValueError for bad topology or input.)doc");
  m.attr("OPENSUBDIV_VERSION") = opensubdiv_version();
}

}  // namespace rotkit::bind
