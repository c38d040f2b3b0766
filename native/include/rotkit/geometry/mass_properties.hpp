// Mass properties of triangle meshes: volume, mass, center of mass, inertia
// tensor, principal frame and the equivalent inertia box.
// Conventions: rotkit/conventions.hpp.
//
// Integration is exact for the polyhedron (signed tetrahedra against a
// reference point, i.e. the divergence theorem), done about the center of the
// vertices' bounding box, never the world origin, so a mesh far away loses no
// precision (DESIGN trap 7). Sums run in blocks of plain additions folded into
// Neumaier-compensated totals: the rounding error does not grow with the
// triangle count.
//
// Modes (MuJoCo's vocabulary):
//   exact   the closed, consistently oriented solid the triangles bound.
//           An open, misoriented or non-manifold mesh is an error (MeshError)
//           naming the problem and suggesting 'shell' or 'convex'. A closed
//           mesh whose normals all point inwards (negative volume) is
//           reported (diagnostics.inverted) and integrated as if flipped.
//   shell   a uniform thin surface: density is mass per unit area.
//   convex  the solid convex hull of all the vertices (the triangles are only
//           diagnosed); see rotkit/geometry/convex_hull.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "rotkit/conventions.hpp"

namespace rotkit {

enum class MassMode { exact, shell, convex };

// A mesh that cannot give the requested mass properties (open, misoriented,
// zero volume, ...). what() names the problem and what to use instead.
class MeshError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A vertex coordinate that is NaN or infinite; what() names the first one.
class NonFiniteError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Topology and geometry checks of a triangle mesh. Triangles that repeat a
// vertex index are counted as degenerate and left out of the edge counts.
struct MeshDiagnostics {
  std::size_t num_vertices = 0;          // #V
  std::size_t num_triangles = 0;         // #T
  std::size_t degenerate_triangles = 0;  // repeated index or |e1 x e2| <= 1e-12 |e1| |e2|
  std::size_t boundary_edges = 0;        // undirected edges used by exactly one triangle
  std::size_t nonmanifold_edges = 0;     // undirected edges used by three or more triangles
  std::size_t misoriented_edges = 0;     // edges used twice in the same direction
  bool closed = false;                   // every edge used exactly twice, in opposite directions
  bool consistently_oriented = false;    // no edge used twice in the same direction (and manifold)
  bool inverted = false;                 // closed and consistent, but the total signed volume is negative
  double signed_volume = 0.0;            // divergence-theorem volume as the triangles are oriented
};

struct MassProperties {
  MassMode mode = MassMode::exact;
  double volume = 0.0;         // solid volume (exact, convex: of the hull); shell: enclosed volume if closed, else NaN
  double area = 0.0;           // surface area (convex: of the hull)
  double mass = 0.0;           // density * volume (shell: density * area)
  vec3 center_of_mass{0.0};    // in the vertices' coordinates
  mat3 inertia{0.0};           // inertia tensor about the center of mass: integral of (|r|^2 E - r r^T) dm
  vec3 principal_moments{0.0};  // eigenvalues of inertia, descending (units: mass * length^2)
  quat principal_orientation{1.0, 0.0, 0.0, 0.0};  // columns of R: principal axes of the moments above; w >= 0
  vec3 box_size{0.0};          // equivalent solid box (same mass and principal moments): full side lengths
                               // along the principal axes, s_i^2 = 6/m (I_j + I_k - I_i)
  vec3 box_center{0.0};        // = center_of_mass (the box's pose is box_center + principal_orientation)
  bool box_clamped = false;    // some s_i^2 was negative beyond rounding (no solid box has these moments): set to 0
  std::size_t hull_triangles = 0;  // convex mode: triangles of the hull that was integrated
  MeshDiagnostics diagnostics;     // of the input triangles
};

// vertices   #V by 3 row-major positions (checked here: NonFiniteError for NaN or inf)
// triangles  #T by 3 row-major vertex indices (checked here: std::invalid_argument when out of range)
// density    mass per unit volume (shell: per unit area), > 0
// Throws MeshError when the mode cannot be applied to this mesh.
MassProperties mass_properties(const double* vertices, std::size_t num_vertices, const std::int32_t* triangles,
                               std::size_t num_triangles, double density = 1.0, MassMode mode = MassMode::exact);
MassProperties mass_properties(const double* vertices, std::size_t num_vertices, const std::int64_t* triangles,
                               std::size_t num_triangles, double density = 1.0, MassMode mode = MassMode::exact);

// The checks alone (same arguments as mass_properties).
MeshDiagnostics mesh_diagnostics(const double* vertices, std::size_t num_vertices, const std::int32_t* triangles,
                                 std::size_t num_triangles);
MeshDiagnostics mesh_diagnostics(const double* vertices, std::size_t num_vertices, const std::int64_t* triangles,
                                 std::size_t num_triangles);

// The equivalent box of mass m and principal moments I (descending): full
// side lengths, s_i^2 = 6/m (I_j + I_k - I_i); negative squares are set to 0
// and reported in *clamped (may be null).
vec3 inertia_box_size(double mass, const vec3& principal_moments, bool* clamped = nullptr);

const char* mass_mode_name(MassMode mode);

}  // namespace rotkit
