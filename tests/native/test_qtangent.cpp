#include "rotkit/geometry/qtangent.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "testing.hpp"

namespace rotkit::geometry {
namespace {

// Angle between two vectors, atan2 form (exact near 0).
double angle(const vec3& a, const vec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// A random right-handed orthonormal frame from an axis-angle rotation (Rodrigues,
// written out in testing.hpp independently of rotkit) and that rotation's
// quaternion (cos(a/2), sin(a/2) u), the independent reference.
struct Frame {
  vec3 t, n;
  quat q;
};
Frame random_frame(std::mt19937_64& rng) {
  const vec3 axis = glm::normalize(testing::random_vec(rng));
  const double a = std::uniform_real_distribution<double>(0.0, 2.0 * M_PI)(rng);
  const mat3 R = testing::rodrigues(axis, a);
  const double s = std::sin(0.5 * a);
  return Frame{R[0], R[2], quat(std::cos(0.5 * a), s * axis.x, s * axis.y, s * axis.z)};
}

double random_sign(std::mt19937_64& rng) { return (rng() & 1) ? -1.0 : 1.0; }

TEST(QTangent, EncodesTheRotationWithColumnsTBN) {
  std::mt19937_64 rng(2201);
  for (int i = 0; i < 20000; ++i) {
    const Frame f = random_frame(rng);
    const double sign = random_sign(rng);
    // T tilted toward N and both scaled: Gram-Schmidt must recover the frame.
    const double tilt = std::uniform_real_distribution<double>(-3.0, 3.0)(rng);
    quat q;
    EXPECT_EQ(qtangent_encode(2.5 * (f.t + tilt * f.n), 0.01 * f.n, sign, &q), kFallbackNone);
    EXPECT_NEAR(glm::length(q), 1.0, 1e-15);
    EXPECT_EQ(q.w < 0.0, sign < 0.0);
    EXPECT_GE(std::abs(q.w), kQTangentBias);
    if (std::abs(f.q.w) > 2 * kQTangentBias) {
      EXPECT_QUAT_NEAR(q, f.q, 2e-15);
    } else {  // moved to the bias: at most asin(bias) away on the unit sphere
      EXPECT_QUAT_NEAR(q, f.q, 2 * kQTangentBias);
    }
  }
}

TEST(QTangent, DecodeRecoversTheFrameAndItsHandedness) {
  std::mt19937_64 rng(2202);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Frame f = random_frame(rng);
    const double sign = random_sign(rng);
    quat q;
    qtangent_encode(f.t, f.n, sign, &q);
    const TangentFrame d = qtangent_decode(q);
    EXPECT_EQ(d.sign, sign);
    worst = std::max({worst, angle(d.tangent, f.t), angle(d.normal, f.n)});
    EXPECT_NEAR(glm::dot(d.tangent, d.normal), 0.0, 1e-15);
    // The bitangent of the decoded frame is sign * N x T.
    const vec3 b = d.sign * glm::cross(d.normal, d.tangent);
    EXPECT_NEAR(glm::dot(b, sign * glm::cross(f.n, f.t)), 1.0, 1e-12);
  }
  EXPECT_LE(worst, 2.0 * std::asin(kQTangentBias));
}

TEST(QTangent, HalfTurnsGetTheBiasAndTurnTheFrameByAtMostTwiceIt) {
  // w = 0 exactly: a half turn about any axis; T = R e_x, N = R e_z.
  std::mt19937_64 rng(2203);
  for (int i = 0; i < 2000; ++i) {
    const vec3 u = glm::normalize(testing::random_vec(rng));
    const mat3 R = testing::rodrigues(u, M_PI);
    for (double sign : {1.0, -1.0}) {
      quat q;
      qtangent_encode(R[0], R[2], sign, &q);
      EXPECT_DOUBLE_EQ(std::abs(q.w), kQTangentBias);
      EXPECT_EQ(std::signbit(q.w), sign < 0.0);
      EXPECT_NEAR(glm::length(q), 1.0, 1e-15);
      const TangentFrame d = qtangent_decode(q);
      EXPECT_LE(angle(d.tangent, R[0]), 2.0 * std::asin(kQTangentBias) + 1e-15);
      EXPECT_LE(angle(d.normal, R[2]), 2.0 * std::asin(kQTangentBias) + 1e-15);
    }
  }
}

TEST(QTangent, DegenerateFramesFallBackAndAreNeverNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const vec3 n(0.3, -0.4, 0.866);
  struct Case {
    vec3 t, n;
    unsigned flags;
  };
  const Case cases[] = {
      {vec3(0.0), n, kFallbackTangent},                                  // zero tangent
      {2.0 * n, n, kFallbackTangent},                                    // parallel
      {-n + vec3(1e-9, 0.0, 0.0), n, kFallbackTangent},                  // antiparallel within 1e-6 rad
      {vec3(nan, 0.0, 0.0), n, kFallbackTangent},                        // NaN tangent
      {vec3(1.0, 0.0, 0.0), vec3(0.0), kFallbackNormal},                 // zero normal: N = +Z, T kept
      {vec3(0.0, 0.0, 5.0), vec3(0.0), kFallbackNormal | kFallbackTangent},  // and T along the fallback N
      {vec3(0.0), vec3(inf, 0.0, 0.0), kFallbackNormal | kFallbackTangent},
  };
  for (const Case& c : cases) {
    for (double sign : {1.0, -1.0}) {
      quat q;
      EXPECT_EQ(qtangent_encode(c.t, c.n, sign, &q), c.flags);
      EXPECT_TRUE(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z));
      EXPECT_NEAR(glm::length(q), 1.0, 1e-15);
      EXPECT_EQ(q.w < 0.0, sign < 0.0);
      const TangentFrame d = qtangent_decode(q);
      const vec3 want_n = (c.flags & kFallbackNormal) ? vec3(0.0, 0.0, 1.0) : glm::normalize(c.n);
      EXPECT_LE(angle(d.normal, want_n), 1e-4);
      EXPECT_NEAR(glm::dot(d.tangent, d.normal), 0.0, 1e-15);
    }
  }
  // A zero normal with a usable tangent keeps the tangent: N = +Z, T = +X here.
  vec3 t, nn;
  orthonormal_tangent_frame(vec3(1.0, 0.0, 0.0), vec3(0.0), &t, &nn);
  EXPECT_EQ(t, vec3(1.0, 0.0, 0.0));
  EXPECT_EQ(nn, vec3(0.0, 0.0, 1.0));
  // Just above the parallel tolerance the tangent is kept, and exact.
  const vec3 e = glm::normalize(glm::cross(n, vec3(1.0, 0.0, 0.0)));
  EXPECT_EQ(orthonormal_tangent_frame(n + 1e-5 * e, n, &t, &nn), kFallbackNone);
  EXPECT_LE(angle(t, e), 1e-10);
}

TEST(QTangent, FallbackTangentIsAUnitPerpendicular) {
  std::mt19937_64 rng(2204);
  for (int i = 0; i < 20000; ++i) {
    vec3 n = glm::normalize(testing::random_vec(rng));
    if (i < 6) {  // the six axes first
      n = vec3(0.0);
      n[i / 2] = (i % 2) ? -1.0 : 1.0;
    }
    const vec3 p = perpendicular_unit(n);
    EXPECT_NEAR(glm::length(p), 1.0, 1e-15);
    EXPECT_NEAR(glm::dot(p, n), 0.0, 1e-15);
  }
  EXPECT_EQ(perpendicular_unit(vec3(0.0, 0.0, 1.0)), vec3(1.0, 0.0, 0.0));
}

TEST(QTangent, BatchJobIsBitForBitThePerFrameEncoder) {
  // Random non-unit, non-perpendicular frames mixed with the special ones (fallbacks,
  // half turns that get the bias, huge and tiny vectors), in an odd count.
  std::mt19937_64 rng(2205);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> t, n, s;
  auto add = [&](const vec3& a, const vec3& b, double sign) {
    t.insert(t.end(), {a.x, a.y, a.z});
    n.insert(n.end(), {b.x, b.y, b.z});
    s.push_back(sign);
  };
  for (int i = 0; i < 20001; ++i) {
    const vec3 a = testing::random_vec(rng), b = testing::random_vec(rng);
    switch (i % 10) {
      case 3: add(vec3(0.0), b, 1.0); break;
      case 5: add(b * 3.0, b, -1.0); break;
      case 6: add(a, vec3(nan, 0.0, 0.0), 1.0); break;
      case 7: {
        const mat3 R = testing::rodrigues(a, M_PI);
        add(R[0], R[2], -1.0);
        break;
      }
      case 8: add(a * 1e-160, b * 1e170, 1.0); break;
      default: add(a, b, random_sign(rng));
    }
  }
  const std::size_t count = s.size();
  std::vector<double> q(4 * count);
  std::vector<std::uint8_t> flags(count, 255);
  qtangent_encode_n(t.data(), n.data(), s.data(), count, q.data(), flags.data());
  for (std::size_t i = 0; i < count; ++i) {
    quat want;
    const unsigned f = qtangent_encode(vec3_from(&t[3 * i]), vec3_from(&n[3 * i]), s[i], &want);
    ASSERT_EQ(flags[i], f) << i;
    const double w[4] = {want.w, want.x, want.y, want.z};
    for (int k = 0; k < 4; ++k) ASSERT_EQ(q[4 * i + k], w[k]) << i << " " << k;  // exactly
  }
  // and without the fallback output
  std::vector<double> q2(4 * count);
  qtangent_encode_n(t.data(), n.data(), s.data(), count, q2.data(), nullptr);
  EXPECT_EQ(q, q2);
}

// --- Quantizers: each within the bound its bits allow (docs/qtangent.md derives them).

// Angle by which a frame may move when its |w| is raised to the bias.
const double kBiasAngle = 2.0 * std::asin(kQTangentBias);

template <class Roundtrip>
void check_quantizer(std::uint64_t seed, double bound, Roundtrip&& roundtrip) {
  std::mt19937_64 rng(seed);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const Frame f = random_frame(rng);
    const double sign = random_sign(rng);
    quat q;
    qtangent_encode(f.t, f.n, sign, &q);
    const TangentFrame d = qtangent_decode(roundtrip(q, sign));
    ASSERT_EQ(d.sign, sign);
    worst = std::max({worst, angle(d.tangent, f.t), angle(d.normal, f.n)});
  }
  EXPECT_LE(worst, bound);
  EXPECT_GE(worst, 0.3 * bound);  // the bound is not vacuous
}

TEST(QTangentQuantize, Int16WithinItsBound) {
  const double h = 0.5 / 32767.0;  // half a step per component
  check_quantizer(2211, kBiasAngle + 2.0 * std::asin(2.0 * h), [](const quat& q, double) {
    std::int16_t c[4];
    qtangent_to_int16(q, c);
    EXPECT_EQ(c[0] < 0, q.w < 0.0);
    EXPECT_NE(c[0], 0);
    return qtangent_from_int16(c);
  });
}

TEST(QTangentQuantize, Rgba8WithinItsBound) {
  const double h = 1.0 / 255.0;
  check_quantizer(2212, kBiasAngle + 2.0 * std::asin(2.0 * h), [](const quat& q, double) {
    std::uint8_t c[4];
    qtangent_to_rgba8(q, c);
    EXPECT_EQ(c[0] >= 128, q.w > 0.0);
    return qtangent_from_rgba8(c);
  });
}

TEST(QTangentQuantize, Smallest3WithinItsBoundAndSignOnlyFromOutside) {
  const double e = 1.0 / (1023.0 * std::sqrt(2.0));  // half a step of a stored component
  const double r = std::sqrt(0.75) + std::sqrt(3.0) * e;
  const double s3 = std::sqrt(3.0) * e / std::sqrt(1.0 - r * r);
  check_quantizer(2213, 2.0 * kBiasAngle + 2.0 * s3, [](const quat& q, double sign) {
    const std::uint32_t c = qtangent_to_smallest3(q);
    EXPECT_EQ(c, qtangent_to_smallest3(-q));  // q and -q: one code, so no handedness in it
    return qtangent_from_smallest3(c, sign);
  });
  // The identity: w dropped, the three zeros within half a step.
  const quat id = qtangent_from_smallest3(qtangent_to_smallest3(quat(1.0, 0.0, 0.0, 0.0)), -1.0);
  EXPECT_LT(id.w, -0.999999);
}

TEST(Octahedral, MapRoundTripsAndHitsItsCorners) {
  std::mt19937_64 rng(2221);
  for (int i = 0; i < 20000; ++i) {
    const vec3 v = glm::normalize(testing::random_vec(rng));
    double u, w;
    octahedral_from_unit(v, &u, &w);
    EXPECT_LE(std::abs(u), 1.0);
    EXPECT_LE(std::abs(w), 1.0);
    EXPECT_LE(angle(unit_from_octahedral(u, w), v), 1e-15);
  }
  double u, w;
  octahedral_from_unit(vec3(0.0, 0.0, 1.0), &u, &w);
  EXPECT_EQ(u, 0.0);
  EXPECT_EQ(w, 0.0);
  octahedral_from_unit(vec3(0.0, 0.0, -1.0), &u, &w);  // the folded pole: a corner of the square
  EXPECT_EQ(std::abs(u), 1.0);
  EXPECT_EQ(std::abs(w), 1.0);
  EXPECT_EQ(unit_from_octahedral(-1.0, 1.0), vec3(0.0, 0.0, -1.0));
}

TEST(Octahedral, FramesWithinTheirBoundWithTheSignBit) {
  for (int bits : {8, 12, 15}) {
    std::mt19937_64 rng(2222 + bits);
    const double h = 1.0 / (std::ldexp(1.0, bits) - 1.0);
    const double bound = std::asin(3.0 * std::sqrt(2.0) * h);
    double worst = 0.0;
    for (int i = 0; i < 100000; ++i) {
      const Frame f = random_frame(rng);
      const double sign = random_sign(rng);
      std::uint16_t c[4];
      EXPECT_EQ(octahedral_frame_encode(f.t, f.n, sign, bits, c), kFallbackNone);
      EXPECT_EQ((c[3] & 0x8000u) != 0, sign < 0.0);
      for (int k = 0; k < 4; ++k) EXPECT_LT(c[k] & 0x7FFFu, 1u << bits);
      const TangentFrame d = octahedral_frame_decode(c, bits);
      ASSERT_EQ(d.sign, sign);
      worst = std::max({worst, angle(d.tangent, f.t), angle(d.normal, f.n)});
    }
    EXPECT_LE(worst, bound) << bits;
    EXPECT_GE(worst, 0.3 * bound) << bits;
  }
}

}  // namespace
}  // namespace rotkit::geometry
