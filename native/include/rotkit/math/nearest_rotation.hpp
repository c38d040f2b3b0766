// The rotation nearest to a 3x3 matrix with scale or shear (polar decomposition).
// Conventions: rotkit/conventions.hpp.
#pragma once

#include "rotkit/conventions.hpp"
#include "rotkit/status.hpp"

namespace rotkit::math {

// Max |M^T M - I| (0 for an exact rotation): how far M is from orthonormal.
double orthonormality_error(const mat3& M);

// R = the orthonormal polar factor of M (M = R P, P symmetric positive
// definite): the rotation nearest to M in the Frobenius norm. Removes uniform
// and non-uniform scale and shear, at any magnitude. Code::singular when M is
// rank deficient to working precision (its smallest singular value below
// ~1e-13 of its largest, as a pivoted QR measures it), Code::reflection when
// det M < 0 (the sign is reliable above that rank test). Scaled Newton
// iteration (Higham), at most 40 steps; the result is as accurate as M
// determines it (to about 1e-16 |M| / (s2 + s3), with s2, s3 the two smaller
// singular values).
Result<mat3> nearest_rotation(const mat3& M);

}  // namespace rotkit::math
