// The run-time choice of quats_from_euler_fast's path (fast_trig_many.hpp), and its scalar loop. Compiled
// for the x86-64 baseline; only fast_trig_many_avx2.cpp is built with -mavx2.
#include "rotkit/math/fast_trig_many.hpp"

#include <cstdlib>
#include <cstring>

#include "rotkit/math/fast_trig.hpp"

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace rotkit::math {
namespace detail {

bool cpu_has_avx2() {
  static const bool has = [] {
    const char* cap = std::getenv("ROTKIT_TRIG_ISA");
    if (cap && std::strcmp(cap, "sse2") == 0) return false;
#if defined(__x86_64__)
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (!__get_cpuid(1, &a, &b, &c, &d)) return false;
    const bool osxsave = c & (1u << 27), avx = c & (1u << 28);
    if (!osxsave || !avx) return false;
    unsigned xcr0 = 0, xcr0_hi = 0;
    __asm__("xgetbv" : "=a"(xcr0), "=d"(xcr0_hi) : "c"(0));
    if ((xcr0 & 0x6u) != 0x6u || !__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;  // XMM, YMM state
    return (b & (1u << 5)) != 0;
#else
    return false;
#endif
  }();
  return has;
}

void quats_from_euler_fast_scalar(const double* ex, const double* ey, const double* ez, std::size_t n,
                                  EulerOrder o, double* wxyz) {
  for (std::size_t i = 0; i < n; ++i) {
    const quat q = quat_from_euler_fast(vec3(ex[i], ey[i], ez[i]), o);
    wxyz[4 * i] = q.w, wxyz[4 * i + 1] = q.x, wxyz[4 * i + 2] = q.y, wxyz[4 * i + 3] = q.z;
  }
}

#if !defined(__x86_64__)
void quats_from_euler_fast_avx2(const double* ex, const double* ey, const double* ez, std::size_t n,
                                EulerOrder o, double* wxyz) {
  quats_from_euler_fast_scalar(ex, ey, ez, n, o, wxyz);
}
#endif

}  // namespace detail

void quats_from_euler_fast(const double* ex, const double* ey, const double* ez, std::size_t n, EulerOrder o,
                           double* wxyz) {
  if (n >= 4 && detail::cpu_has_avx2())
    detail::quats_from_euler_fast_avx2(ex, ey, ez, n, o, wxyz);
  else
    detail::quats_from_euler_fast_scalar(ex, ey, ez, n, o, wxyz);
}

}  // namespace rotkit::math
