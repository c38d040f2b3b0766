// Mass properties of triangle meshes: volume, mass, center of mass, inertia
// tensor, principal frame and the equivalent inertia box.
// Conventions: rotkit/conventions.hpp.
//
// Integration is exact for the polyhedron (signed tetrahedra against a
// reference point, i.e. the divergence theorem), done about the center of the
// vertices' bounding box, never the world origin, so a mesh far away loses no
// precision (the numerical trap "mass properties about the world origin" in
// DESIGN.md). Sums run in blocks of plain additions folded into
// Neumaier-compensated totals: the rounding error does not grow with the
// triangle count.
//
// Modes (MuJoCo's vocabulary):
//   exact   the closed, consistently oriented solid the triangles bound.
//           An open, misoriented or non-manifold mesh is Code::unsuitable_mesh,
//           naming the problem and suggesting 'shell' or 'convex'. A closed
//           mesh whose normals all point inwards (negative volume) is
//           reported (diagnostics.inverted) and integrated as if flipped.
//   shell   a uniform thin surface: density is mass per unit area.
//   convex  the solid convex hull of all the vertices (the triangles are only
//           diagnosed); see rotkit/geometry/convex_hull.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "rotkit/conventions.hpp"
#include "rotkit/status.hpp"

namespace rotkit::geometry {

enum class MassMode { exact, shell, convex };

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

// vertices   #V by 3 row-major positions, at least one (checked here:
//            Code::non_finite naming the first NaN or inf)
// triangles  #T by 3 row-major vertex indices (checked here: Code::out_of_range
//            naming the first out of range, as triangle_index_error)
// density    mass per unit volume (shell: per unit area): check_density
// Code::unsuitable_mesh when the mode cannot be applied to this mesh (no
// triangles, open, misoriented, zero volume or area, no convex hull), naming
// the problem; Code::invalid_argument for no vertices or a bad density,
// Code::overflow for coordinates or a density too large for the sums.
Result<MassProperties> mass_properties(const double* vertices, std::size_t num_vertices,
                                       const std::int32_t* triangles, std::size_t num_triangles,
                                       double density = 1.0, MassMode mode = MassMode::exact);
Result<MassProperties> mass_properties(const double* vertices, std::size_t num_vertices,
                                       const std::int64_t* triangles, std::size_t num_triangles,
                                       double density = 1.0, MassMode mode = MassMode::exact);

// The checks alone (same arguments and errors as mass_properties, less the mode's).
Result<MeshDiagnostics> mesh_diagnostics(const double* vertices, std::size_t num_vertices,
                                         const std::int32_t* triangles, std::size_t num_triangles);
Result<MeshDiagnostics> mesh_diagnostics(const double* vertices, std::size_t num_vertices,
                                         const std::int64_t* triangles, std::size_t num_triangles);

// The vertices mass_properties integrates, from positions as a caller holds
// them: out[i] = M (p_i, 1) for a row-major 4x4 affine transform M (world from
// object space), or p_i itself when M is null; float32 positions (Blender's)
// are widened to double on the way, in one pass (two threads when large).
// Code::invalid_argument if M is not finite or its last row is not (0, 0, 0, 1).
Status load_points(const float* points, std::size_t num_points, const double* M, double* out);
Status load_points(const double* points, std::size_t num_points, const double* M, double* out);

// The instruction set of the kernels mass_properties runs on this CPU, chosen
// at run time: "sse2", "avx2" or "avx512" (capped by ROTKIT_MASS_ISA).
const char* mass_kernel_isa();

// Code::invalid_argument unless density is positive and finite.
Status check_density(double density);

// The Code::out_of_range error of index `value` at flat position `position`
// of the triangles (triangle position / 3, corner position % 3) for
// num_vertices vertices: what mass_properties returns for one, for callers
// that find it first (an unsigned index the int64 view cannot hold).
Status triangle_index_error(std::size_t position, std::uint64_t value, std::size_t num_vertices);

// The solid box with mass m and principal moments I (descending): full side
// lengths along the principal axes, s_i^2 = 6/m (I_j + I_k - I_i).
struct InertiaBox {
  vec3 size{0.0};
  bool clamped = false;  // some s_i^2 was negative beyond rounding (no solid box has these moments): set to 0
};
InertiaBox inertia_box(double mass, const vec3& principal_moments);

// "exact", "shell" or "convex", and back (Code::invalid_argument for another name).
const char* mass_mode_name(MassMode mode);
Result<MassMode> parse_mass_mode(const std::string& name);

}  // namespace rotkit::geometry
