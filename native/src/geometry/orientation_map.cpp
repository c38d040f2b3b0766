// The orientation-map rasterizer (rotkit/geometry/orientation_map.hpp).
#include "rotkit/geometry/orientation_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "rotkit/geometry/qtangent.hpp"
#include "rotkit/parallel.hpp"

namespace rotkit::geometry {

namespace {

vec3 vec3_at(const double* p, std::size_t i) { return vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]); }

// Texel RGBA of a unit QTangent: (x, y, z, w) / 2 + 1/2, or the rgba8 codes / 255.
void store_texel(const quat& q, TexelEncoding encoding, float* out) {
  if (encoding == TexelEncoding::kRgba8) {
    std::uint8_t c[4];  // [w, x, y, z]
    qtangent_to_rgba8(q, c);
    out[0] = static_cast<float>(c[1] / 255.0);
    out[1] = static_cast<float>(c[2] / 255.0);
    out[2] = static_cast<float>(c[3] / 255.0);
    out[3] = static_cast<float>(c[0] / 255.0);
  } else {
    out[0] = static_cast<float>(0.5 * q.x + 0.5);
    out[1] = static_cast<float>(0.5 * q.y + 0.5);
    out[2] = static_cast<float>(0.5 * q.z + 0.5);
    out[3] = static_cast<float>(0.5 * q.w + 0.5);
  }
}

// Bilinear sample of the normal map at uv (repeat wrapping), decoded to 2 c - 1.
vec3 sample_normal_map(const OrientationMapJob& job, double u, double v) {
  const int w = job.normal_map_width, h = job.normal_map_height, ch = job.normal_map_channels;
  const double x = u * w - 0.5, y = v * h - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  auto wrap = [](long long i, int n) { return static_cast<int>(((i % n) + n) % n); };
  const int x0 = wrap(static_cast<long long>(fx), w), x1 = wrap(static_cast<long long>(fx) + 1, w);
  const int y0 = wrap(static_cast<long long>(fy), h), y1 = wrap(static_cast<long long>(fy) + 1, h);
  auto at = [&](int xi, int yi) {
    const float* p = job.normal_map + (static_cast<std::size_t>(yi) * w + xi) * ch;
    return vec3(p[0], p[1], p[2]);
  };
  const vec3 c = (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x1, y0)) + ay * ((1 - ax) * at(x0, y1) + ax * at(x1, y1));
  return 2.0 * c - vec3(1.0);
}

// The QTangent of the interpolated frame at one texel.
quat texel_frame(const OrientationMapJob& job, const vec3& t, const vec3& n, double sign, double u, double v) {
  quat q;
  if (!job.normal_map) {
    if (job.space == OrientationSpace::kTangent) return quat(1.0, 0.0, 0.0, 0.0);
    qtangent_encode(t, n, sign, &q);
    return q;
  }
  const vec3 m = sample_normal_map(job, u, v);
  if (job.space == OrientationSpace::kTangent) {
    qtangent_encode(vec3(1.0, 0.0, 0.0), m, 1.0, &q);
    return q;
  }
  vec3 t0, n0;
  orthonormal_tangent_frame(t, n, &t0, &n0);
  const vec3 b0 = sign * glm::cross(n0, t0);
  qtangent_encode(t0, m.x * t0 + m.y * b0 + m.z * n0, sign, &q);
  return q;
}

// Rasterizes every triangle into rows [row0, row1).
void rasterize_rows(const OrientationMapJob& job, int row0, int row1) {
  const double W = job.width, H = job.height;
  for (std::size_t f = 0; f < job.triangle_count; ++f) {
    const std::int32_t* c = job.triangles + 3 * f;
    // Pixel coordinates: texel (i, j) sits at (i, j).
    double px[3], py[3];
    for (int k = 0; k < 3; ++k) {
      px[k] = job.uvs[2 * c[k]] * W - 0.5;
      py[k] = job.uvs[2 * c[k] + 1] * H - 0.5;
    }
    const double area = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
    if (!(std::abs(area) > 0.0) || !std::isfinite(1.0 / area)) continue;  // zero UV area: no texel
    const double ymin = std::min({py[0], py[1], py[2]}), ymax = std::max({py[0], py[1], py[2]});
    const double xmin = std::min({px[0], px[1], px[2]}), xmax = std::max({px[0], px[1], px[2]});
    const int j0 = std::max(row0, static_cast<int>(std::ceil(std::max(ymin, -1.0))));
    const int j1 = std::min(row1 - 1, static_cast<int>(std::floor(std::min(ymax, H))));
    if (j0 > j1) continue;
    const int i0 = std::max(0, static_cast<int>(std::ceil(std::max(xmin, -1.0))));
    const int i1 = std::min(job.width - 1, static_cast<int>(std::floor(std::min(xmax, W))));
    if (i0 > i1) continue;
    const vec3 t[3] = {vec3_at(job.tangents, c[0]), vec3_at(job.tangents, c[1]), vec3_at(job.tangents, c[2])};
    const vec3 n[3] = {vec3_at(job.normals, c[0]), vec3_at(job.normals, c[1]), vec3_at(job.normals, c[2])};
    const double sign = job.signs[c[0]] + job.signs[c[1]] + job.signs[c[2]] < 0.0 ? -1.0 : 1.0;
    const double inv = 1.0 / area;
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        // Barycentrics by edge functions, each the signed area opposite a corner.
        const double b0 = ((px[1] - i) * (py[2] - j) - (px[2] - i) * (py[1] - j)) * inv;
        const double b1 = ((px[2] - i) * (py[0] - j) - (px[0] - i) * (py[2] - j)) * inv;
        const double b2 = 1.0 - b0 - b1;
        if (b0 < 0.0 || b1 < 0.0 || b2 < 0.0) continue;
        const std::size_t texel = static_cast<std::size_t>(j) * job.width + i;
        const quat q = texel_frame(job, b0 * t[0] + b1 * t[1] + b2 * t[2], b0 * n[0] + b1 * n[1] + b2 * n[2], sign,
                                   (i + 0.5) / W, (j + 0.5) / H);
        store_texel(q, job.encoding, job.pixels + 4 * texel);
        job.coverage[texel] = 0;
      }
    }
  }
}

// The margin: pass k fills each empty texel next to one filled before pass k.
void grow_margin(const OrientationMapJob& job) {
  const int w = job.width, h = job.height;
  static const int kOrder[8][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}, {-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
  std::vector<std::size_t> frontier, next;
  for (std::size_t t = 0; t < static_cast<std::size_t>(w) * h; ++t)
    if (job.coverage[t] == 0) frontier.push_back(t);
  for (int pass = 1; pass <= job.margin && !frontier.empty(); ++pass) {
    next.clear();
    for (std::size_t t : frontier) {  // the candidates: empty neighbours of the last pass's texels
      const int i = static_cast<int>(t % w), j = static_cast<int>(t / w);
      for (const auto& d : kOrder) {
        const int a = i + d[0], b = j + d[1];
        if (a < 0 || b < 0 || a >= w || b >= h) continue;
        const std::size_t s = static_cast<std::size_t>(b) * w + a;
        if (job.coverage[s] != kTexelEmpty) continue;
        job.coverage[s] = static_cast<std::uint8_t>(pass);  // claimed; its source chosen below
        next.push_back(s);
      }
    }
    for (std::size_t s : next) {  // each takes its first neighbour (fixed order) filled before this pass
      const int i = static_cast<int>(s % w), j = static_cast<int>(s / w);
      for (const auto& d : kOrder) {
        const int a = i + d[0], b = j + d[1];
        if (a < 0 || b < 0 || a >= w || b >= h) continue;
        const std::size_t src = static_cast<std::size_t>(b) * w + a;
        if (job.coverage[src] < pass) {
          std::copy(job.pixels + 4 * src, job.pixels + 4 * src + 4, job.pixels + 4 * s);
          break;
        }
      }
    }
    frontier.swap(next);
  }
}

Status invalid(const std::string& what) { return Status(Code::invalid_argument, what); }

}  // namespace

Status OrientationMapJob::Validate() const {
  if (width < 1 || height < 1 || width > kMaxOrientationMapSide || height > kMaxOrientationMapSide)
    return invalid("the image size " + std::to_string(width) + " x " + std::to_string(height) + " is not within 1.." +
                   std::to_string(kMaxOrientationMapSide) + " per side");
  if (margin < 0 || margin > kMaxOrientationMargin)
    return invalid("the margin " + std::to_string(margin) + " is not within 0.." +
                   std::to_string(kMaxOrientationMargin));
  if (!pixels || !coverage) return invalid("the output buffers are missing");
  if (corners && (!uvs || !tangents || !normals || !signs)) return invalid("a corner array is missing");
  if (triangle_count && !triangles) return invalid("the triangle array is missing");
  for (std::size_t i = 0; i < corners; ++i)
    if (signs[i] != 1.0 && signs[i] != -1.0)
      return invalid("the sign of corner " + std::to_string(i) + " is not +1 or -1");
  for (std::size_t k = 0; k < 3 * triangle_count; ++k)
    if (triangles[k] < 0 || static_cast<std::size_t>(triangles[k]) >= corners)
      return Status(Code::out_of_range, "triangle " + std::to_string(k / 3) + " refers to corner " +
                                            std::to_string(triangles[k]) + ", outside 0.." +
                                            std::to_string(static_cast<long long>(corners) - 1));
  if (normal_map) {
    if (normal_map_width < 1 || normal_map_height < 1 || (normal_map_channels != 3 && normal_map_channels != 4))
      return invalid("the normal map must be height x width x 3 or 4 with both sides >= 1");
    const std::size_t n = static_cast<std::size_t>(normal_map_width) * normal_map_height * normal_map_channels;
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(normal_map[i])) return Status(Code::non_finite, "the normal map has NaN or inf");
  }
  return Status();
}

Status OrientationMapJob::Run() const {
  Status s = Validate();
  if (!s.ok()) return s;
  const std::size_t texels = static_cast<std::size_t>(width) * height;
  std::fill(coverage, coverage + texels, kTexelEmpty);
  float identity[4];
  store_texel(quat(1.0, 0.0, 0.0, 0.0), encoding, identity);
  for (std::size_t t = 0; t < texels; ++t) std::copy(identity, identity + 4, pixels + 4 * t);
  run_two(height >= 2, [&](int part) {
    const int mid = height / 2;
    if (part)
      rasterize_rows(*this, mid, height);
    else
      rasterize_rows(*this, 0, height >= 2 ? mid : height);
  });
  if (zero_area_triangles) {
    std::size_t count = 0;
    for (std::size_t f = 0; f < triangle_count; ++f) {
      const std::int32_t* c = triangles + 3 * f;
      const double* a = uvs + 2 * c[0];
      const double* b = uvs + 2 * c[1];
      const double* d = uvs + 2 * c[2];
      if ((b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]) == 0.0) ++count;
    }
    *zero_area_triangles = count;
  }
  grow_margin(*this);
  return Status();
}

}  // namespace rotkit::geometry
