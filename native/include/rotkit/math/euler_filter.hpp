// Euler filter: angle sequences made continuous without changing the rotation.
// Conventions: rotkit/conventions.hpp; angles as in rotkit/math/euler.hpp.
//
// An Euler rotation has, besides whole turns of each angle, one other set of
// angles for every rotation: (x_i + pi, pi - x_j, x_k + pi) for the order's
// axes i, j, k (first, middle, last applied), the same formula in all six
// orders up to whole turns. A filtered frame is, of those two sets each moved
// by whole turns per angle toward the previous filtered frame, the one
// nearest to it (Euclidean distance of the angle triples).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rotkit/math/euler.hpp"

namespace rotkit::math {

// The other Euler set of the same rotation: (e_i + pi, pi - e_j, e_k + pi).
vec3 euler_alternate(const vec3& angles, EulerOrder order);

// One sequence of #n frames, in order:
//   angles     #n by 3 input angles [x, y, z], radians
//   start      3 angles the first frame is moved toward, or null: then the
//              first frame stays as it is
//   out        #n by 3 filtered angles (the same rotation as the input, frame
//              by frame)
//   alternate  #n, or null: 1 where out holds the other set of the input's
//              rotation, else 0 (out - input is then whole turns per angle)
// Returns the number of frames from the second on whose correction (set and
// turns per angle) differs from the previous frame's: the flips removed.
std::size_t euler_filter(const double* angles, std::size_t n, EulerOrder order, const double* start, double* out,
                         std::uint8_t* alternate);

// #count sequences of #n frames each, one after another in angles / out /
// alternate (as above), start: #count by 3 or null; flips: #count. Sequences
// are split over two threads from kParallelItems frames in all on.
void euler_filter_sequences(const double* angles, std::size_t count, std::size_t n, EulerOrder order,
                            const double* start, double* out, std::uint8_t* alternate, std::int64_t* flips);

}  // namespace rotkit::math
