// quat_from_euler_fast over many angle triples, four at a time with AVX2 where the CPU has it (chosen at run
// time): bit for bit the scalar function's results (the same operations in the same order, no fused
// multiply-adds), for the fitted conversion's per-sample loops.
#pragma once

#include <cstddef>

#include "rotkit/math/euler.hpp"

namespace rotkit::math {

// quat_from_euler_fast(vec3(ex[i], ey[i], ez[i]), o) for i < n into wxyz[4 i .. 4 i + 3] as w, x, y, z.
void quats_from_euler_fast(const double* ex, const double* ey, const double* ez, std::size_t n, EulerOrder o,
                           double* wxyz);

namespace detail {
// The two paths, for the tests: the scalar loop, and the AVX2 one (only where cpu_has_avx2()).
void quats_from_euler_fast_scalar(const double* ex, const double* ey, const double* ez, std::size_t n,
                                  EulerOrder o, double* wxyz);
void quats_from_euler_fast_avx2(const double* ex, const double* ey, const double* ez, std::size_t n,
                                EulerOrder o, double* wxyz);
// AVX2 with the OS saving the YMM registers (CPUID and XGETBV), unless ROTKIT_TRIG_ISA=sse2.
bool cpu_has_avx2();
}  // namespace detail

}  // namespace rotkit::math
