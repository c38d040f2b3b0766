// Rotation Toolkit conventions. Written once here (and in docs/conventions.md);
// every other header refers to this block.
//
//  * Hamilton quaternions: i*i = j*j = k*k = i*j*k = -1, so i*j = k.
//  * Active rotations of column vectors: v' = R v. R2 * R1 applies R1 first;
//    for quaternions q2 * q1 applies q1 first, and v' = q v q^-1.
//  * Right-handed coordinates, Z up, angles in radians (as in Blender).
//  * At every array boundary (Python, flat buffers):
//      quaternion       [w, x, y, z]                (mathutils order)
//      dual quaternion  [rw, rx, ry, rz, dw, dx, dy, dz], dual = 1/2 (0, t) * real
//      3x3 / 4x4 matrix row-major, m[row][col] (like mathutils.Matrix and numpy)
//  * Inside C++ we use GLM: glm::dquat stores (x, y, z, w) in memory but its
//    four-scalar constructor is glm::dquat(w, x, y, z); glm::dmat3 is
//    column-major, m[col][row]. Never rely on GLM memory layout across the
//    boundary: convert with the functions below and nothing else.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace rotkit {

using quat = glm::dquat;
using vec3 = glm::dvec3;
using mat3 = glm::dmat3;
using mat4 = glm::dmat4;

// q from a [w, x, y, z] array.
inline quat quat_from_wxyz(const double* p) { return quat(p[0], p[1], p[2], p[3]); }

// Writes q as [w, x, y, z].
inline void quat_to_wxyz(const quat& q, double* p) {
  p[0] = q.w;
  p[1] = q.x;
  p[2] = q.y;
  p[3] = q.z;
}

inline vec3 vec3_from(const double* p) { return vec3(p[0], p[1], p[2]); }

inline void vec3_to(const vec3& v, double* p) {
  p[0] = v.x;
  p[1] = v.y;
  p[2] = v.z;
}

// Row-major 3x3 array -> GLM (column-major): m[col][row] = a[row * 3 + col].
inline mat3 mat3_from_rowmajor(const double* a) {
  mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[c][r] = a[r * 3 + c];
  return m;
}

// GLM 3x3 -> row-major array: a[row * 3 + col] = m[col][row].
inline void mat3_to_rowmajor(const mat3& m, double* a) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a[r * 3 + c] = m[c][r];
}

// Row-major 4x4 array -> GLM (column-major).
inline mat4 mat4_from_rowmajor(const double* a) {
  mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = a[r * 4 + c];
  return m;
}

// GLM 4x4 -> row-major array.
inline void mat4_to_rowmajor(const mat4& m, double* a) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a[r * 4 + c] = m[c][r];
}

}  // namespace rotkit
