#include "rotkit/geometry/quads.hpp"

#include <string>

#include "rotkit/parallel.hpp"

#include "rotkit/status.hpp"

namespace rotkit::geometry {

namespace {

// Quads from which the passes below take a second thread (each quad's result its own).
constexpr std::size_t kParallelQuads = std::size_t(1) << 15;

bool quads_in_range_form_quads(const std::int32_t* corner_verts, const std::int32_t* corner_edges, std::size_t q0,
                               std::size_t q1, const std::int32_t* edge_verts, std::size_t edges) {
  for (std::size_t s = 4 * q0; s < 4 * q1; s += 4) {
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

}  // namespace

bool corners_form_quads(const std::int32_t* corner_verts, const std::int32_t* corner_edges, std::size_t corners,
                        const std::int32_t* edge_verts, std::size_t edges) {
  if (corners % 4 != 0) return false;
  bool ok[2] = {true, true};
  split_in_two_shared(corners / 4, kParallelQuads, [&](std::size_t q0, std::size_t q1) {
    ok[q0 != 0] = quads_in_range_form_quads(corner_verts, corner_edges, q0, q1, edge_verts, edges);
  });
  return ok[0] && ok[1];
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

Status split_quads_in_range(const std::int32_t* corner_verts, std::size_t q0, std::size_t q1, const float* positions,
                            std::size_t nv, std::int32_t* out) {
  for (std::size_t i = q0; i < q1; ++i) {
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

}  // namespace

Status split_quads(const std::int32_t* corner_verts, std::size_t quads, const float* positions, std::size_t nv,
                   std::int32_t* out) {
  Status half[2];
  split_in_two_shared(quads, kParallelQuads, [&](std::size_t q0, std::size_t q1) {
    half[q0 != 0] = split_quads_in_range(corner_verts, q0, q1, positions, nv, out);
  });
  return half[0].ok() ? half[1] : half[0];  // the first bad corner: the first half's, if it has one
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
