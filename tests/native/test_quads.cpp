// Quads as triangles: Blender's split rule, checked against the fold test written out with doubles
// on planar, folded and random quads; the quads-only test on quads, triangles and longer faces.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "rotkit/geometry/quads.hpp"

using namespace rotkit::geometry;

namespace {

// The fold test in double, written from its definition (the first split's two triangle normals
// point the same way when the quad's diagonal 0-2 folds it over: Blender then splits along 1-3).
bool folds_double(const float* p, const std::int32_t* q) {
  double d[3][3];
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) d[k][c] = double(p[3 * q[k + 1] + c]) - double(p[3 * q[0] + c]);
  auto cross = [](const double* a, const double* b, double* r) {
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
  };
  double a[3], b[3];
  cross(d[0], d[1], a);
  cross(d[2], d[1], b);
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] > 0.0;
}

}  // namespace

TEST(Quads, SplitFollowsTheFoldTest) {
  // Quad 0: a planar convex square (no fold: 0 1 2 / 0 2 3). Quad 1: vertex 3 pulled inside past
  // the diagonal 0-2 (a dart: the 0-2 split folds it over, so 0 1 3 / 1 2 3).
  const std::vector<float> p = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,  // square
                                2, 0, 0, 3, 0, 0, 3, 1, 0, 2.8f, 0.2f, 0};  // dart
  const std::int32_t q[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  std::vector<std::int32_t> t(12);
  ASSERT_TRUE(split_quads(q, 2, p.data(), 8, t.data()).ok());
  EXPECT_EQ(t, (std::vector<std::int32_t>{0, 1, 2, 0, 2, 3, 4, 5, 7, 5, 6, 7}));
  std::mt19937_64 rng(11);
  std::normal_distribution<float> g;
  const std::size_t n = 100000, nv = 150000;  // above the two-thread threshold (2^15 quads)
  std::vector<float> pos(3 * nv);
  for (float& x : pos) x = g(rng);
  std::vector<std::int32_t> quads(4 * n);
  std::uniform_int_distribution<std::int32_t> pick(0, nv - 1);
  for (auto& v : quads) v = pick(rng);
  std::vector<std::int32_t> out(6 * n);
  ASSERT_TRUE(split_quads(quads.data(), n, pos.data(), nv, out.data()).ok());
  std::size_t flips = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t* v = &quads[4 * i];
    const bool f = folds_double(pos.data(), v);
    flips += f;
    const std::vector<std::int32_t> want = f ? std::vector<std::int32_t>{v[0], v[1], v[3], v[1], v[2], v[3]}
                                             : std::vector<std::int32_t>{v[0], v[1], v[2], v[0], v[2], v[3]};
    EXPECT_EQ(std::vector<std::int32_t>(out.begin() + 6 * i, out.begin() + 6 * i + 6), want) << "quad " << i;
  }
  EXPECT_GT(flips, n / 10);  // both splits occur on random quads
  EXPECT_LT(flips, n - n / 10);
}

TEST(Quads, SplitNamesAnIndexOutOfRange) {
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::int32_t q[4] = {0, 1, 2, 3};
  std::int32_t t[6];
  const rotkit::Status s = split_quads(q, 1, p, 3, t);
  EXPECT_EQ(s.code(), rotkit::Code::out_of_range);
  EXPECT_NE(s.message().find("corner 3"), std::string::npos) << s.message();
}

TEST(Quads, SplitOnTwoThreadsNamesTheFirstIndexOutOfRange) {
  const std::size_t n = 100000, nv = 1000;
  std::vector<float> pos(3 * nv, 0.0f);
  for (std::size_t v = 0; v < nv; ++v) pos[3 * v] = static_cast<float>(v);
  std::vector<std::int32_t> q(4 * n);
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = static_cast<std::int32_t>(i % nv);
  std::vector<std::int32_t> t(6 * n);
  std::vector<std::int32_t> late = q, both = q;
  late[4 * (n - 2) + 1] = -1;  // only in the second thread's half
  both[4 * (n - 2) + 1] = -1;
  both[4 * 10 + 2] = static_cast<std::int32_t>(nv);  // and one in the first half, before it
  const rotkit::Status a = split_quads(late.data(), n, pos.data(), nv, t.data());
  EXPECT_EQ(a.code(), rotkit::Code::out_of_range);
  EXPECT_NE(a.message().find("corner " + std::to_string(4 * (n - 2) + 1) + " "), std::string::npos) << a.message();
  const rotkit::Status b = split_quads(both.data(), n, pos.data(), nv, t.data());
  EXPECT_NE(b.message().find("corner 42 "), std::string::npos) << b.message();
  EXPECT_TRUE(split_quads(q.data(), n, pos.data(), nv, t.data()).ok());
}

TEST(Quads, CornersFormQuadsOnTwoThreadsFindsABrokenQuadInEitherHalf) {
  // A strip of n quads: vertices 0..n on the bottom row, n+1..2n+1 on the top; quad i is
  // (i, i + 1, top(i + 1), top(i)); edges: bottom i, top i, rungs i.
  const std::size_t n = 100000;
  const auto top = [&](std::size_t i) { return static_cast<std::int32_t>(n + 1 + i); };
  std::vector<std::int32_t> ev, cv, ce;
  for (std::size_t i = 0; i < n; ++i) ev.insert(ev.end(), {static_cast<std::int32_t>(i), static_cast<std::int32_t>(i + 1)});
  for (std::size_t i = 0; i < n; ++i) ev.insert(ev.end(), {top(i), top(i + 1)});
  for (std::size_t i = 0; i <= n; ++i) ev.insert(ev.end(), {static_cast<std::int32_t>(i), top(i)});
  const auto bottom_edge = [](std::size_t i) { return static_cast<std::int32_t>(i); };
  const auto top_edge = [&](std::size_t i) { return static_cast<std::int32_t>(n + i); };
  const auto rung = [&](std::size_t i) { return static_cast<std::int32_t>(2 * n + i); };
  for (std::size_t i = 0; i < n; ++i) {
    cv.insert(cv.end(), {static_cast<std::int32_t>(i), static_cast<std::int32_t>(i + 1), top(i + 1), top(i)});
    ce.insert(ce.end(), {bottom_edge(i), rung(i + 1), top_edge(i), rung(i)});
  }
  const std::size_t edges = ev.size() / 2;
  EXPECT_TRUE(corners_form_quads(cv.data(), ce.data(), cv.size(), ev.data(), edges));
  for (std::size_t broken : {std::size_t(7), n - 3}) {  // one quad in each thread's half
    std::vector<std::int32_t> c = ce;
    c[4 * broken + 2] = bottom_edge(broken);  // the top corner's edge now runs along the bottom
    EXPECT_FALSE(corners_form_quads(cv.data(), c.data(), cv.size(), ev.data(), edges)) << "quad " << broken;
  }
}

TEST(Quads, CornersFormQuadsOnlyForQuads) {
  // Two quads sharing an edge: vertices 0..5, edges along each quad's boundary.
  const std::int32_t cv[8] = {0, 1, 4, 3, 1, 2, 5, 4};
  const std::int32_t ev[14] = {0, 1, 1, 4, 4, 3, 3, 0, 1, 2, 2, 5, 5, 4};
  const std::int32_t ce[8] = {0, 1, 2, 3, 4, 5, 6, 1};
  EXPECT_TRUE(corners_form_quads(cv, ce, 8, ev, 7));
  // A triangle (0 1 4) then a pentagon (1 2 5 4 3): 8 corners too, but read 4 by 4 they are not
  // quads (corner 2's edge 4-0 does not end at corner 3's vertex 1).
  const std::int32_t cv2[8] = {0, 1, 4, 1, 2, 5, 4, 3};
  const std::int32_t ev2[16] = {0, 1, 1, 4, 4, 0, 1, 2, 2, 5, 5, 4, 4, 3, 3, 1};
  const std::int32_t ce2[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_FALSE(corners_form_quads(cv2, ce2, 8, ev2, 8));
  const std::int32_t bad_edge[8] = {0, 1, 2, 3, 4, 5, 6, 9};
  EXPECT_FALSE(corners_form_quads(cv, bad_edge, 8, ev, 7));
  EXPECT_FALSE(corners_form_quads(cv, ce, 6, ev, 7));  // not a multiple of 4
}

TEST(Quads, FaceSizesFromTheCornersEdges) {
  // A triangle (0 1 2), a quad (0 2 3 4) starting at the triangle's first vertex, a pentagon
  // (4 3 5 6 7). Edges numbered as they are met.
  const std::vector<std::int32_t> cv = {0, 1, 2, 0, 2, 3, 4, 4, 3, 5, 6, 7};
  std::vector<std::int32_t> ev, ce;
  auto edge = [&](std::int32_t a, std::int32_t b) {
    for (std::size_t e = 0; e < ev.size() / 2; ++e)
      if ((ev[2 * e] == a && ev[2 * e + 1] == b) || (ev[2 * e] == b && ev[2 * e + 1] == a))
        return static_cast<std::int32_t>(e);
    ev.push_back(b);  // stored either way round
    ev.push_back(a);
    return static_cast<std::int32_t>(ev.size() / 2 - 1);
  };
  const std::vector<std::vector<std::int32_t>> faces = {{0, 1, 2}, {0, 2, 3, 4}, {4, 3, 5, 6, 7}};
  for (const auto& f : faces)
    for (std::size_t k = 0; k < f.size(); ++k) ce.push_back(edge(f[k], f[(k + 1) % f.size()]));
  std::vector<std::int32_t> sizes(cv.size() / 3 + 1);
  const rotkit::Result<std::size_t> r =
      face_sizes_from_edges(cv.data(), ce.data(), cv.size(), ev.data(), ev.size() / 2, sizes.data());
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(*r, 3u);
  EXPECT_EQ(std::vector<std::int32_t>(sizes.begin(), sizes.begin() + 3), (std::vector<std::int32_t>{3, 4, 5}));
  // The last face cut short: corners left over, named.
  const rotkit::Result<std::size_t> cut =
      face_sizes_from_edges(cv.data(), ce.data(), cv.size() - 1, ev.data(), ev.size() / 2, sizes.data());
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.code(), rotkit::Code::bad_topology);
  EXPECT_NE(cut.message().find("corner 10"), std::string::npos) << cut.message();
  // An edge that does not touch its corner's vertex.
  std::vector<std::int32_t> ce2 = ce;
  ce2[4] = ce[0];  // corner 4 (vertex 2) given edge 0-1
  const rotkit::Result<std::size_t> bad =
      face_sizes_from_edges(cv.data(), ce2.data(), cv.size(), ev.data(), ev.size() / 2, sizes.data());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("corner 4"), std::string::npos) << bad.message();
}
