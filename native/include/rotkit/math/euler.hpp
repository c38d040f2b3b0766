// Euler angles with exactly Blender's six rotation orders.
// Conventions: rotkit/conventions.hpp.
//
// Angles are always stored as [x, y, z] (the angle about each axis, radians),
// whatever the order, like mathutils.Euler. The order names the axis applied
// first: 'XYZ' is R = Rz(z) Ry(y) Rx(x) (X first), 'ZYX' is R = Rx Ry Rz.
#pragma once

#include <cstddef>
#include <string>

#include "rotkit/conventions.hpp"
#include "rotkit/status.hpp"

namespace rotkit::math {

// Named as Blender spells the orders, in lower case: EulerOrder::xyz is 'XYZ'.
enum class EulerOrder { xyz, xzy, yxz, yzx, zxy, zyx };

// Parses "XYZ" ... "ZYX" (as Blender spells them) or the same in lower case ("zxy" is "ZXY":
// Blender's order, which is also SciPy's lower-case, extrinsic, name for it); mixed case and
// anything else: Code::invalid_argument.
Result<EulerOrder> parse_euler_order(const std::string& name);

// Unit quaternion of the Euler rotation (product of the three axis rotations).
quat quat_from_euler(const vec3& angles, EulerOrder order);

// Euler angles of q / |q|: of the two solutions (middle angle in [-pi/2, pi/2]
// and its mirror) the one with the smallest sum of |angles|, as mathutils'
// Quaternion.to_euler(order). At exact gimbal lock the last angle is 0 and the
// first carries the rest. The last angle is derived from the first (Day's
// method), so the result reproduces q to rounding everywhere, also next to
// gimbal lock (where mathutils, in float32, already sets the last angle to 0
// for cos(middle) < 1.9e-6 and so may split first/last differently).
vec3 euler_from_quat(const quat& q, EulerOrder order);

// As above, but each of the two solutions is moved by multiples of 2 pi (and
// single-axis flips) toward `previous`, and the closer one is returned: like
// mathutils' to_euler(order, compatible) (mathutils' compatible_eul rules).
vec3 euler_from_quat_compatible(const quat& q, EulerOrder order, const vec3& previous);

// euler_from_quat_compatible in two halves, so a long sequence can compute the
// (costly) solutions in parallel and pick them in order:
// the two Euler solutions of q (second: the middle angle mirrored), and
vec3 euler_solutions_from_quat(const quat& q, EulerOrder order, vec3* second);
// of two solutions, the one closer to `previous` after each is moved toward it.
vec3 euler_pick_compatible(vec3 first, vec3 second, const vec3& previous);

// Euler angles along a sequence, continuous (no 2 pi jumps, no branch flips
// between neighbours: what an F-curve needs), in the same two halves:
//
// 1. euler_solutions_from_quat of each of #count quaternions, split over two
//    threads from kParallelItems on (the costly half).
//    q_wxyz  #count by 4 [w, x, y, z], each normalized first
//    first, second  #count by 3, the two solutions of each
//    Code::degenerate, nothing written, if a quaternion is zero (fails
//    quat_is_nonzero), naming the first by its element.
Status euler_solutions_from_quats(const double* q_wxyz, std::size_t count, EulerOrder order, double* first,
                                  double* second);

// 2. The choice along one sequence of #n elements, in order: element 0 the
//    solution with the smaller sum of |angles| (as euler_from_quat) or, with
//    `start`, the one closer to start (as euler_from_quat_compatible); element
//    i the one closer to element i - 1's choice.
//    first, second  #n by 3 (from euler_solutions_from_quats)
//    start          3 angles, or null
//    out            #n by 3
void euler_unwrap(const double* first, const double* second, std::size_t n, const double* start, double* out);

}  // namespace rotkit::math
