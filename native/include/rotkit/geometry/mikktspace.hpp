// MikkTSpace tangents (Morten Mikkelsen's tangent space, the one Blender's calc_tangents, glTF and
// most engines use) of a mesh given as Blender stores it: positions per vertex, and per face
// corner its vertex, normal and UV. Written from the algorithm's description; the steps:
//
//  * Faces of 3 or 4 corners (longer faces are an error: MikkTSpace takes triangles and quads).
//    A quad is split along its shorter diagonal in UV space (0-2 unless 1-3 is strictly shorter;
//    on a tie, along the shorter diagonal in space, 0-2 on a tie again): (0 1 2)(0 2 3) or
//    (0 1 3)(1 2 3).
//  * Corners with identical position, normal and UV (== on the float values, so -0 equals +0)
//    are one vertex of the tangent space.
//  * A triangle with two corners at the same position is degenerate. The others get the
//    first-order tangent (vOs) and bitangent (vOt) directions from positions and UVs and their
//    magnitudes; the UV area's sign says whether the UV map keeps the orientation. A triangle
//    with zero UV area or zero magnitudes takes the orientation of the first group it joins.
//    The two proper triangles of a quad are given one orientation (that of the larger UV area).
//  * Triangles around a vertex that share an edge (the two corners of the edge the same vertices)
//    and have one orientation form a group; a vertex can have several groups (UV mirroring).
//  * A corner's tangent is the angle-weighted sum (the corner's angle, both edges projected into
//    the plane of the normal, by the polynomial acos Blender uses) of its group's triangle tangents, each projected into that plane
//    and normalized; the two triangles of a quad meeting at a corner average theirs. The sign is
//    +1 where the orientation is kept, else -1. (Angular threshold 180 degrees, as Blender runs
//    it: a group splits only where directions are exactly opposite.)
//  * Corners of degenerate triangles take the tangent space of the first proper triangle corner
//    of the same (welded) vertex; the missing corner of a quad with one degenerate triangle takes
//    that of its corner at the same position. A corner nothing reaches keeps (1, 0, 0), sign -1 (as
//    in Blender: a face whose UVs are all one point, not welded to a neighbour, gets that).
// Conventions: rotkit/conventions.hpp.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rotkit/status.hpp"

namespace rotkit::geometry {

// MikkTSpace tangent and bitangent sign of every face corner.
//   positions     #nv by 3 float32
//   corner_verts  #corners vertex indices (Blender's loops, face after face)
//   face_sizes    #faces corner counts (3 or 4), summing to corners
//   normals       #corners by 3 float32 corner normals (unit, as Blender gives them)
//   uvs           #corners by 2 float32 texture coordinates
//   tangents      #corners by 3 float32 out (unit, in the plane of the corner's normal)
//   signs         #corners float32 out, +1 or -1 (bitangent = sign * normal x tangent)
// Errors: Code::invalid_argument when face sizes do not sum to corners, Code::bad_topology naming
// a face of fewer than 3 or more than 4 corners, Code::out_of_range naming a corner whose vertex
// is out of range, Code::non_finite naming a corner with a NaN or infinite input. Outputs are
// unspecified on error.
Status mikktspace_tangents(const float* positions, std::size_t nv, const std::int32_t* corner_verts,
                           std::size_t corners, const std::int32_t* face_sizes, std::size_t faces,
                           const float* normals, const float* uvs, float* tangents, float* signs);

}  // namespace rotkit::geometry
