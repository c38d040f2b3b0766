// Line-segment geometry for viewport overlays: orientation triads, tangent
// frames and oriented boxes, written into flat float32 buffers that become GPU
// batches (or baked geometry) as they are. Conventions: rotkit/conventions.hpp.
//
// Every builder writes pairs of vertices (one line segment per pair):
//   positions  #vertices by 3 floats (x, y, z)
//   colors     #vertices by 4 floats (r, g, b, a), the same for both ends
// The caller allocates both buffers with the sizes the *_vertices() helpers give.
#pragma once

#include <cstddef>

#include "rotkit/conventions.hpp"
#include "rotkit/status.hpp"

namespace rotkit::geometry {

// RGBA per local axis: rgba[0] for X, [1] for Y, [2] for Z.
struct AxisColors {
  float rgba[3][4];
};

// Red, green, blue (opaque) for X, Y, Z.
AxisColors default_axis_colors();

// Colors of left-handed (mirrored-UV) tangent frames: orange, cyan, pale blue,
// so they are told apart from right-handed red/green/blue at a glance.
AxisColors default_left_handed_colors();

// A scalar or per-element value: element i reads values[i * stride] (stride 0
// broadcasts values[0]).
struct Strided {
  const double* values = nullptr;
  std::size_t stride = 0;
  double operator[](std::size_t i) const { return values[i * stride]; }
};

constexpr std::size_t kTriadVertices = 6;  // 3 segments (X, Y, Z) per frame
constexpr std::size_t kBoxVertices = 24;   // 12 edges per box

// Triads from affine transforms.
// matrices   #N by 16, row-major 4x4 (like mathutils.Matrix): origin = column 3,
//            axis i = column i of the upper 3x3
// sizes      segment length in world units (normalize_axes) or, without
//            normalize_axes, a factor on the matrix's own (scaled) axis columns
// Writes kTriadVertices * N vertices: origin -> origin + size * axis, X then Y
// then Z per frame. A zero axis column draws a zero-length segment.
void triad_lines_from_matrices(const double* matrices, std::size_t n, Strided sizes, bool normalize_axes,
                               const AxisColors& colors, float* positions, float* out_colors);

// Triads from positions and rotations.
// origins  #N by 3;  quats  #N by 4 [w, x, y, z] (normalized here);  sizes in world units.
// Code::degenerate naming the element if a quaternion has zero length.
Status triad_lines_from_quats(const double* origins, const double* quats, std::size_t n, Strided sizes,
                              const AxisColors& colors, float* positions, float* out_colors);

// Tangent frames (Blender's MikkTSpace data, per face corner or per vertex).
// points    #N by 3 frame origins
// tangents  #N by 3;  normals  #N by 3;  signs  #N bitangent signs (Blender:
//           bitangent = sign * cross(normal, tangent))
// Draws unit(tangent), sign * unit(cross(normal, tangent)), unit(normal), each
// scaled by size. Frames with sign < 0 (left-handed) use left_colors instead of
// colors. Zero-length vectors draw zero-length segments.
// transform  nullptr, or a 4 by 4 row-major affine matrix (column vectors) the
//           frames are moved by first: points by it, tangents by its linear part L,
//           normals by L's inverse transpose (L itself where L is singular), and
//           with det L < 0 (mirroring) the signs negated, so each bitangent keeps
//           its direction (sign * cross(normal, tangent) would flip with L).
void tangent_frame_lines(const double* points, const double* tangents, const double* signs,
                         const double* normals, std::size_t n, Strided sizes, const AxisColors& colors,
                         const AxisColors& left_colors, float* positions, float* out_colors,
                         const double* transform = nullptr);
// The same from float32 frames (MikkTSpace's own precision, as Blender and mikktspace_tangents
// give them), read as they are: each value widened exactly, then the same double arithmetic, so
// the lines equal those of the frames converted to float64 first.
void tangent_frame_lines(const float* points, const float* tangents, const float* signs, const float* normals,
                         std::size_t n, Strided sizes, const AxisColors& colors, const AxisColors& left_colors,
                         float* positions, float* out_colors, const double* transform = nullptr);

// Oriented boxes: the 12 edges of each box.
// centers  #N by 3;  quats  #N by 4 [w, x, y, z];  sizes  #N by 3 full side
// lengths along the box's local X, Y, Z.
// Writes kBoxVertices * N vertices: the 4 edges parallel to local X (in X's
// color), then the 4 along Y, then the 4 along Z.
// Code::degenerate naming the element if a quaternion has zero length.
Status box_lines(const double* centers, const double* quats, const double* sizes, std::size_t n,
                 const AxisColors& colors, float* positions, float* out_colors);

constexpr std::size_t kArrowVertices = 6;  // shaft + two head strokes

// Angular velocity arrows from two rotations dt apart (finite difference).
// origins  #N by 3;  before, after  #N by 4 [w, x, y, z] world rotations at
// t and t + dt (normalized here; q and -q are the same rotation)
// omega = log(after * before^-1) * 2 / dt (rad per time unit, world axes),
// taking the shorter way round; the arrow runs from the origin to
// origin + scale * omega with a head of two strokes, all in `rgba`.
// Code::invalid_argument for dt <= 0, Code::degenerate naming the element of a
// zero quaternion.
Status angular_velocity_lines(const double* origins, const double* before, const double* after, std::size_t n,
                              double dt, double scale, const float rgba[4], float* positions,
                              float* out_colors);

// Thin tubes around line segments, for baking an overlay into renderable geometry.
// positions  #2S by 3 floats: segment s runs from vertex 2s to vertex 2s + 1
// radius     tube radius (world units);  sides  3..64 vertices around each ring
// Writes 2 * sides ring vertices per segment (the ring at the start, then the
// ring at the end) into out_vertices (#2S*sides by 3 floats) and sides quads
// per segment into out_quads (#S*sides by 4 vertex indices), wound so their
// normals point away from the axis. A zero-length segment gives a collapsed tube.
// check_line_tubes' errors, before anything is written (callers that size the
// buffers by `sides` call it first).
Status line_tubes(const float* positions, std::size_t segments, double radius, int sides, float* out_vertices,
                  int* out_quads);

// Code::invalid_argument unless radius is positive and finite and sides in 3..64.
Status check_line_tubes(double radius, int sides);

}  // namespace rotkit::geometry
