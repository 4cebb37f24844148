#include "clearance/poly/detail/procedure1.h"

#include <algorithm>
#include <cstdint>

namespace clearance::poly::detail {
namespace {

// Split-axis choice for Procedure 1 (beyond seed): the relative second difference of the
// coefficients along each axis at the midpoints of the box edges, |a(mid) - (a(v0) + a(v1))/2|
// / scale. Returns the coarse axes where it exceeds d_eps / 2; none when only axes already at
// eps1 are curved (the fit error cannot be reduced by splitting); all coarse axes when no axis
// is curved (the error is a twist or interior curvature) or a midpoint is undefined.
std::vector<size_t> CurvedAxes(const IntBox& b, const std::vector<size_t>& coarse, const PolynomialOptions& opt,
                               size_t k, EvaluationCache& cache) {
  const size_t nv = size_t{1} << k;
  std::vector<Eigen::VectorXd> vc(nv);
  Eigen::VectorXd scale;
  for (size_t v = 0; v < nv; ++v) {
    const EvaluatedPoint* p = cache.Lookup(Vertex(b, v));
    vc[v] = p->coefficients;  // defined: the box has a fit
    if (v == 0) {
      scale = vc[v].cwiseAbs();
    } else {
      scale = scale.cwiseMax(vc[v].cwiseAbs());
    }
  }
  const double floor = std::max(1e-9 * scale.maxCoeff(), 1e-300);
  scale = scale.cwiseMax(floor);
  bool undefined = false;
  auto curvature = [&](size_t axis) {
    double c = 0.0;
    for (size_t v = 0; v < nv; ++v) {
      if (v & (size_t{1} << axis)) continue;
      const EvaluatedPoint p = cache.Get(EdgeMidpoint(b, v, axis), Purpose::kPartition);
      if (!p.defined) {
        undefined = true;
        continue;
      }
      const Eigen::VectorXd d = p.coefficients - 0.5 * (vc[v] + vc[v | (size_t{1} << axis)]);
      c = std::max(c, d.cwiseAbs().cwiseQuotient(scale).maxCoeff());
    }
    return c;
  };
  std::vector<size_t> chosen;
  for (size_t i : coarse) {
    if (curvature(i) > 0.5 * opt.d_eps) chosen.push_back(i);
  }
  if (undefined) return coarse;
  if (!chosen.empty()) return chosen;
  for (size_t i = 0; i < k; ++i) {
    if (std::find(coarse.begin(), coarse.end(), i) != coarse.end()) continue;
    if (curvature(i) > 0.5 * opt.d_eps && !undefined) return {};
  }
  return coarse;
}

}  // namespace

std::vector<PartitionLeaf> PartitionUnitBox(const PolynomialOptions& opt, size_t k, EvaluationCache& cache,
                                            BoxFits& fits) {
  std::vector<PartitionLeaf> leaves;
  std::vector<IntBox> queue{IntBox{GridPoint(k, 0), std::vector<int64_t>(k, kGridMax)}};
  // Procedure 1: adaptive partition (seed 001), splitting only the axes that need it.
  while (!queue.empty()) {
    IntBox b = queue.back();
    queue.pop_back();
    const int fit = fits.FitOwn(b, Purpose::kPartition);
    std::vector<size_t> coarse;  // axes still above eps1
    for (size_t i = 0; i < k; ++i) {
      if (!AxisAtResolution(b.side[i], opt.eps1)) coarse.push_back(i);
    }
    std::vector<size_t> axes;
    if (!coarse.empty() && fit < 0) {
      axes = coarse;
    } else if (!coarse.empty() && fits.fit(fit).error > opt.d_eps) {
      if (!(opt.rouche_ratio > 0.0 && fits.Rouche(b, fit) <= opt.rouche_ratio)) {
        axes = opt.anisotropic ? CurvedAxes(b, coarse, opt, k, cache) : coarse;
      }
    }
    if (axes.empty()) {
      leaves.push_back({b, fit});
    } else {
      for (auto& c : Split(b, axes)) queue.push_back(c);
    }
  }
  return leaves;
}

}  // namespace clearance::poly::detail
