// Mesh faces from Blender's corner arrays at memory speed: face sizes, quads as triangles the way
// Blender tessellates them.
// Conventions: rotkit/conventions.hpp.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rotkit/status.hpp"

namespace rotkit::geometry {

// Whether a mesh whose faces all have 4 corners (corners = 4 * faces), read 4 by 4, is made of
// quads: every corner's edge (corner_edges, indices into edge_verts' pairs) joins the corner's
// vertex and the next corner's in its quad, with two distinct vertices, and the quad's opposite
// corners differ. Were some face a triangle or longer, the first such face breaks it (see
// addon/blender/meshes.py). False for an edge index out of range.
bool corners_form_quads(const std::int32_t* corner_verts, const std::int32_t* corner_edges, std::size_t corners,
                        const std::int32_t* edge_verts, std::size_t edges);

// The two triangles of each of `quads` quads (corner_verts: 4 vertex indices each), each quad's two
// together, split as Blender's tessellation does: (0 1 2)(0 2 3), or (0 1 3)(1 2 3) where the first
// split folds over (dot((v1 - v0) x (v2 - v0), (v3 - v0) x (v2 - v0)) > 0 in float, Blender's
// is_quad_flip_v3_first_third_fast, the same operations in the same order). positions: nv by 3
// float32. out: 6 * quads indices. Code::out_of_range naming the corner for an index out of range.
Status split_quads(const std::int32_t* corner_verts, std::size_t quads, const float* positions, std::size_t nv,
                   std::int32_t* out);

// The size of each face of a mesh whose faces' corners are stored face after face (Blender's
// layout), from the corners alone: corner i's edge (corner_edges, into edge_verts' pairs) joins its
// vertex to the next corner's in its face, and the last corner's back to the face's first vertex;
// a face ends where an edge returns to its first vertex (a valid face passes each vertex once), at
// 3 corners or more. sizes gets one entry per face (at most corners / 3). Returns the face count,
// or Code::bad_topology naming the corner where the edges do not close into faces (an edge not at
// its corner's vertex, out of range, or leading elsewhere; corners left over at the end).
Result<std::size_t> face_sizes_from_edges(const std::int32_t* corner_verts, const std::int32_t* corner_edges,
                                          std::size_t corners, const std::int32_t* edge_verts, std::size_t edges,
                                          std::int32_t* sizes);

}  // namespace rotkit::geometry
