// Orientation maps: a UV-space rasterizer that bakes a mesh's tangent frames
// into an RGBA image whose texels are QTangents (rotkit/geometry/qtangent.hpp),
// the talk's "Orientation Map" slide. The job reads the mesh per face corner
// (as Blender's loop triangles give it) and writes texels; docs/orientation_map.md
// has the conventions and the shader that decodes them.
//
// The texel of image column i, row j (row 0 at v = 0, Blender's pixel order) is
// sampled at its centre uv = ((i + 1/2) / width, (j + 1/2) / height). A texel
// centre inside a UV triangle (barycentrics >= 0; on a shared edge the later
// triangle wins) gets the barycentric interpolation of the triangle's corner
// tangents and normals (not normalized: qtangent_encode does that, T made
// perpendicular to N), the bitangent sign of the majority of its corners, and
// that frame's QTangent q = [w, x, y, z] stored as
//   RGBA = (x, y, z, w) / 2 + 1/2
// (kFloat: exactly, for float / half images; kRgba8: the rgba8 quantizer's
// codes / 255). Texels no triangle covers are grown from their neighbours for
// `margin` passes (a texel empty after pass k - 1 takes the value of the first
// of its 8 neighbours, in the order -x, +x, -y, +y, then the diagonals, that was
// filled before pass k), like Cycles' bake margin; the rest get the identity
// frame (0, 0, 0, 1) / 2 + 1/2.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rotkit/status.hpp"

namespace rotkit::geometry {

// Which frame a texel holds.
enum class OrientationSpace {
  kObject,   // (T, B, N) in the mesh's coordinates (object space)
  kTangent,  // the (normal-mapped) frame in the coordinates of the mesh's own (T, B, N)
};

// How a texel stores its QTangent: see the header comment.
enum class TexelEncoding { kFloat, kRgba8 };

// coverage value of a texel no triangle and no margin pass reached.
inline constexpr std::uint8_t kTexelEmpty = 255;
// Largest margin (coverage keeps the pass number in a byte below kTexelEmpty).
inline constexpr int kMaxOrientationMargin = 254;
// Largest image side.
inline constexpr int kMaxOrientationMapSide = 16384;

// The bake as a job (ozz style): inputs, outputs, Validate(), Run().
struct OrientationMapJob {
  // --- Mesh, per face corner.
  const double* uvs = nullptr;        // #corners by 2, texture coordinates (u, v)
  const double* tangents = nullptr;   // #corners by 3, T (any length, object space)
  const double* normals = nullptr;    // #corners by 3, N (any length, object space)
  const double* signs = nullptr;      // #corners, bitangent signs +1 / -1 (B = sign N x T)
  std::size_t corners = 0;
  const std::int32_t* triangles = nullptr;  // #triangles by 3 corner indices
  std::size_t triangle_count = 0;

  // --- Image.
  int width = 0, height = 0;  // texels, 1..kMaxOrientationMapSide
  int margin = 16;            // padding passes, 0..kMaxOrientationMargin
  OrientationSpace space = OrientationSpace::kObject;
  TexelEncoding encoding = TexelEncoding::kFloat;

  // --- Optional tangent-space normal map (OpenGL convention, Y up), colour c
  // in [0, 1] decoding to n = 2 c - 1; sampled bilinearly at the texel's uv
  // with repeat wrapping (its texel centres as above). It perturbs the normal:
  // N' = normalize(n.x t + n.y b + n.z n0) with n0 = N / |N|, t = T made
  // perpendicular to n0, b = sign n0 x t; T is then re-orthogonalized against N'.
  const float* normal_map = nullptr;  // normal_map_height by normal_map_width by normal_map_channels
  int normal_map_width = 0, normal_map_height = 0;
  int normal_map_channels = 0;  // 3 or 4 (the 4th is ignored)

  // --- Outputs.
  float* pixels = nullptr;           // height by width by 4 (RGBA)
  std::uint8_t* coverage = nullptr;  // height by width: 0 rasterized, k filled by margin pass k, kTexelEmpty
  std::size_t* zero_area_triangles = nullptr;  // out (optional): triangles with zero UV area (skipped)

  // Shapes, ranges and indices; signs must be +-1 and inputs finite.
  Status Validate() const;
  // Validate(), then the bake on two threads (rows split in halves).
  Status Run() const;
};

}  // namespace rotkit::geometry
