// The rotation nearest to a 3x3 matrix with scale or shear (polar decomposition).
// Conventions: rotkit/conventions.hpp.
#pragma once

#include "rotkit/conventions.hpp"

namespace rotkit {

enum class MatrixIssue { ok, singular, reflection };

// Max |M^T M - I| (0 for an exact rotation): how far M is from orthonormal.
double orthonormality_error(const mat3& M);

// R = the orthonormal polar factor of M (M = R P, P symmetric positive
// definite): the rotation nearest to M in the Frobenius norm. Removes uniform
// and non-uniform scale and shear. Returns singular when M is (nearly) rank
// deficient (det(M / |M|_F) <= 1e-12) and reflection when det M < 0; R is then
// left unchanged. Scaled Newton iteration (Higham), at most 40 steps.
MatrixIssue nearest_rotation(const mat3& M, mat3* R);

}  // namespace rotkit
