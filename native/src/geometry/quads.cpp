#include "rotkit/geometry/quads.hpp"

#include <string>

#include "rotkit/status.hpp"

namespace rotkit::geometry {

bool corners_form_quads(const std::int32_t* corner_verts, const std::int32_t* corner_edges, std::size_t corners,
                        const std::int32_t* edge_verts, std::size_t edges) {
  if (corners % 4 != 0) return false;
  for (std::size_t s = 0; s < corners; s += 4) {
    const std::int32_t* q = corner_verts + s;
    if (q[0] == q[2] || q[1] == q[3]) return false;
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t e = static_cast<std::uint32_t>(corner_edges[s + k]);
      if (e >= edges) return false;
      const std::int32_t a = edge_verts[2 * e], b = edge_verts[2 * e + 1];
      const std::int32_t v = q[k], w = q[(k + 1) & 3];
      if (a == b || !((a == v && b == w) || (a == w && b == v))) return false;
    }
  }
  return true;
}

namespace {

// Blender's is_quad_flip_v3_first_third_fast, in float: sub, cross, dot as BLI_math writes them.
inline bool folds(const float* v1, const float* v2, const float* v3, const float* v4) {
  const float d12[3] = {v2[0] - v1[0], v2[1] - v1[1], v2[2] - v1[2]};
  const float d13[3] = {v3[0] - v1[0], v3[1] - v1[1], v3[2] - v1[2]};
  const float d14[3] = {v4[0] - v1[0], v4[1] - v1[1], v4[2] - v1[2]};
  const float a[3] = {d12[1] * d13[2] - d12[2] * d13[1], d12[2] * d13[0] - d12[0] * d13[2],
                      d12[0] * d13[1] - d12[1] * d13[0]};
  const float b[3] = {d14[1] * d13[2] - d14[2] * d13[1], d14[2] * d13[0] - d14[0] * d13[2],
                      d14[0] * d13[1] - d14[1] * d13[0]};
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] > 0.0f;
}

}  // namespace

Status split_quads(const std::int32_t* corner_verts, std::size_t quads, const float* positions, std::size_t nv,
                   std::int32_t* out) {
  for (std::size_t i = 0; i < quads; ++i) {
    const std::int32_t* q = corner_verts + 4 * i;
    for (int k = 0; k < 4; ++k)
      if (static_cast<std::uint32_t>(q[k]) >= nv)
        return Status(Code::out_of_range, "corner " + std::to_string(4 * i + k) + " has vertex index " +
                                                  std::to_string(q[k]) + ", out of range for " +
                                                  std::to_string(nv) + " vertices");
    std::int32_t* t = out + 6 * i;
    const bool flip = folds(positions + 3 * static_cast<std::size_t>(q[0]), positions + 3 * static_cast<std::size_t>(q[1]),
                            positions + 3 * static_cast<std::size_t>(q[2]), positions + 3 * static_cast<std::size_t>(q[3]));
    t[0] = q[0];
    t[1] = q[1];
    t[2] = flip ? q[3] : q[2];
    t[3] = flip ? q[1] : q[0];
    t[4] = q[2];
    t[5] = q[3];
  }
  return Status();
}

Result<std::size_t> face_sizes_from_edges(const std::int32_t* corner_verts, const std::int32_t* corner_edges,
                                          std::size_t corners, const std::int32_t* edge_verts, std::size_t edges,
                                          std::int32_t* sizes) {
  std::size_t faces = 0, start = 0;
  auto broken = [](std::size_t i, const std::string& why) {
    return Status(Code::bad_topology, "corner " + std::to_string(i) + ": " + why);
  };
  for (std::size_t i = 0; i < corners; ++i) {
    const std::uint32_t e = static_cast<std::uint32_t>(corner_edges[i]);
    if (e >= edges) return broken(i, "edge index " + std::to_string(corner_edges[i]) + " out of range");
    const std::int32_t a = edge_verts[2 * e], b = edge_verts[2 * e + 1], v = corner_verts[i];
    if (a != v && b != v) return broken(i, "its edge " + std::to_string(e) + " does not touch its vertex");
    const std::int32_t other = a == v ? b : a;
    if (other == corner_verts[start] && i + 1 - start >= 3) {  // back at the face's first vertex: it ends
      sizes[faces++] = static_cast<std::int32_t>(i + 1 - start);
      start = i + 1;
    } else if (i + 1 >= corners || other != corner_verts[i + 1]) {
      return broken(i, "its edge " + std::to_string(e) + " leads neither to the next corner nor back to its face's "
                       "first vertex");
    }
  }
  return faces;
}

}  // namespace rotkit::geometry
