// Catmull-Clark limit surface evaluation (OpenSubdiv Bfr), for limit-surface
// frames. No OpenSubdiv type appears here (see refine.hpp).
//
// Parameters (u, v) are OpenSubdiv's per-face parameterization: a quad's
// [0, 1]^2 with corner k at (0,0), (1,0), (1,1), (0,1); other faces are split
// into one quad sub-face per corner, laid out as tiles in (u, v).
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "rotkit/subdiv/refine.hpp"

namespace rotkit::subdiv {

// Samples on the limit surface; #S samples, arrays row-major.
struct LimitFrames {
  std::vector<int> faces;         // #S cage face of each sample
  std::vector<double> uv;         // #S by 2 (u, v) in that face's parameterization
  std::vector<double> positions;  // #S by 3 limit position P(u, v)
  std::vector<double> du;         // #S by 3 dP/du
  std::vector<double> dv;         // #S by 3 dP/dv
  std::vector<double> normals;    // #S by 3 unit(dP/du x dP/dv); zero where degenerate
};

// Adaptive refinement depth near irregular vertices: Blender's default
// Subdivision Surface "Quality" (3) is the same OpenSubdiv isolation level.
constexpr int kDefaultLimitApproxLevel = 3;

// The limit surface of one cage, prepared once and evaluated many times.
// Boundaries interpolate edges, as in subdivide_uniform.
//
// Near an irregular vertex the surface is approximated below approx_level by
// Gregory patches, whose derivatives differ from finite differences of their
// positions by ~1e-3 relative (the OpenSubdiv approximation-level bias among
// DESIGN.md's numerical traps); a higher approx_level shrinks that region by
// half per level.
class LimitSurface {
 public:
  // Copies the cage. Code::invalid_argument for an approx_level outside
  // 1..10, the cage's first problem as subdivide_uniform's otherwise.
  static Result<LimitSurface> create(const PolyMesh& mesh, int approx_level = kDefaultLimitApproxLevel);
  ~LimitSurface();
  LimitSurface(LimitSurface&&) noexcept;
  LimitSurface& operator=(LimitSurface&&) noexcept;

  std::size_t num_faces() const;

  // Whether face f has a limit surface (false for holes and faces OpenSubdiv
  // cannot evaluate, which grid_frames skips).
  bool has_limit(int face) const;

  // P, dP/du, dP/dv (3 doubles each) at (u, v) of `face`. Code::out_of_range
  // for a face out of range, Code::bad_topology for one without a limit.
  Status evaluate(int face, double u, double v, double P[3], double Du[3], double Dv[3]) const;

  // density^2 samples per quad (per sub-face of other faces), at the centers of
  // a density x density grid of (normalized sub-)face parameters, faces in
  // order. Code::invalid_argument unless density is in 1..64.
  Result<LimitFrames> grid_frames(int density) const;

 private:
  struct Impl;
  explicit LimitSurface(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// One-off: LimitSurface::create(mesh), then its grid_frames(density).
Result<LimitFrames> limit_frames(const PolyMesh& mesh, int density);

}  // namespace rotkit::subdiv
