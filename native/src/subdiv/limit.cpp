#include "rotkit/subdiv/limit.hpp"

#include <cmath>
#include <string>

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>

#include "topology.hpp"

namespace rotkit::subdiv {

using namespace OpenSubdiv;

namespace {

void cross_unit(const double a[3], const double b[3], double out[3]) {
  const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  const double len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  for (int k = 0; k < 3; ++k) out[k] = len > 0.0 ? c[k] / len : 0.0;
}

}  // namespace

struct LimitSurface::Impl {
  std::vector<double> points;  // #V by 3 cage positions
  std::unique_ptr<Far::TopologyRefiner> refiner;
  std::unique_ptr<Bfr::RefinerSurfaceFactory<>> factory;

  // Prepares face f's surface and patch points; false if it has no limit.
  bool prepare(int f, Bfr::Surface<double>& surface, std::vector<double>& patch) const {
    if (!factory->InitVertexSurface<double>(f, &surface)) return false;
    patch.resize(3 * static_cast<std::size_t>(surface.GetNumPatchPoints()));
    surface.PreparePatchPoints(points.data(), Bfr::Surface<double>::PointDescriptor(3), patch.data(),
                               Bfr::Surface<double>::PointDescriptor(3));
    return true;
  }
};

Result<LimitSurface> LimitSurface::create(const PolyMesh& mesh, int approx_level) {
  if (approx_level < 1 || approx_level > 10)
    return Status(Code::invalid_argument,
                  "approx_level must be in 1..10, got " + std::to_string(approx_level));
  Status valid = detail::validate_poly_mesh(mesh);
  if (!valid.ok()) return valid;
  auto impl = std::make_unique<Impl>();
  impl->points.assign(mesh.vertices, mesh.vertices + 3 * mesh.num_vertices);
  Result<std::unique_ptr<Far::TopologyRefiner>> refiner = detail::create_refiner(mesh);
  if (!refiner.ok()) return refiner.status();
  impl->refiner = std::move(*refiner);
  Bfr::SurfaceFactory::Options options;
  options.SetApproxLevelSmooth(approx_level);
  impl->factory = std::make_unique<Bfr::RefinerSurfaceFactory<>>(*impl->refiner, options);
  return LimitSurface(std::move(impl));
}

LimitSurface::LimitSurface(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

LimitSurface::~LimitSurface() = default;
LimitSurface::LimitSurface(LimitSurface&&) noexcept = default;
LimitSurface& LimitSurface::operator=(LimitSurface&&) noexcept = default;

std::size_t LimitSurface::num_faces() const { return static_cast<std::size_t>(impl_->factory->GetNumFaces()); }

bool LimitSurface::has_limit(int face) const {
  if (face < 0 || static_cast<std::size_t>(face) >= num_faces()) return false;
  return impl_->factory->FaceHasLimitSurface(face);
}

Status LimitSurface::evaluate(int face, double u, double v, double P[3], double Du[3], double Dv[3]) const {
  if (face < 0 || static_cast<std::size_t>(face) >= num_faces())
    return Status(Code::out_of_range, "face " + std::to_string(face) + " is out of range for " +
                                          std::to_string(num_faces()) + " faces");
  Bfr::Surface<double> surface;
  std::vector<double> patch;
  if (!impl_->prepare(face, surface, patch))
    return Status(Code::bad_topology, "face " + std::to_string(face) + " has no limit surface");
  const double uv[2] = {u, v};
  surface.Evaluate(uv, patch.data(), Bfr::Surface<double>::PointDescriptor(3), P, Du, Dv);
  return Status();
}

Result<LimitFrames> LimitSurface::grid_frames(int density) const {
  if (density < 1 || density > 64)
    return Status(Code::invalid_argument, "density must be in 1..64, got " + std::to_string(density));
  LimitFrames out;
  Bfr::Surface<double> surface;
  std::vector<double> patch;
  const Bfr::Surface<double>::PointDescriptor desc(3);
  const int nf = static_cast<int>(num_faces());
  for (int f = 0; f < nf; ++f) {
    if (!impl_->prepare(f, surface, patch)) continue;
    const Bfr::Parameterization param = surface.GetParameterization();
    const int tiles = param.HasSubFaces() ? param.GetFaceSize() : 1;
    for (int t = 0; t < tiles; ++t)
      for (int j = 0; j < density; ++j)
        for (int i = 0; i < density; ++i) {
          const double st[2] = {(i + 0.5) / density, (j + 0.5) / density};
          double uv[2] = {st[0], st[1]};
          if (tiles > 1) param.ConvertNormalizedSubFaceToCoord(t, st, uv);
          double P[3], Du[3], Dv[3], N[3];
          surface.Evaluate(uv, patch.data(), desc, P, Du, Dv);
          cross_unit(Du, Dv, N);
          out.faces.push_back(f);
          out.uv.insert(out.uv.end(), uv, uv + 2);
          out.positions.insert(out.positions.end(), P, P + 3);
          out.du.insert(out.du.end(), Du, Du + 3);
          out.dv.insert(out.dv.end(), Dv, Dv + 3);
          out.normals.insert(out.normals.end(), N, N + 3);
        }
  }
  return out;
}

Result<LimitFrames> limit_frames(const PolyMesh& mesh, int density) {
  const Result<LimitSurface> surface = LimitSurface::create(mesh);
  if (!surface.ok()) return surface.status();
  return surface->grid_frames(density);
}

}  // namespace rotkit::subdiv
