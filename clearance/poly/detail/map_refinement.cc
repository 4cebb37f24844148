#include "clearance/poly/detail/map_refinement.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "clearance/poly/affine_fit.h"
#include "clearance/poly/detail/box_grid.h"
#include "clearance/poly/polynomial_roots.h"

namespace clearance::poly::detail {

void RefineUndeterminedMargins(const PolynomialOptions& opt, const DRegion& region, size_t k,
                               const EvaluationCache& evaluations, std::vector<Emitted>* emitted) {
  std::vector<AffineFit> local_fits;  // the local map fits, indexed by `cache` below
  const std::vector<Eigen::VectorXd> xs_all = evaluations.DefinedUnitPoints();
  const std::vector<Eigen::VectorXd> cs_all = evaluations.DefinedCoefficients();
  const double reach = opt.eps1 * kResolutionSlack;
  std::map<GridPoint, int> cache;  // index into local_fits (-1: none) by window centre
  for (auto& e : *emitted) {
    if (e.removed || e.out.label != BoxLabel::kUndetermined || e.out.centre_margin_true || e.fit < 0) continue;
    // Window centred on the eps2 cell holding the box centre, so sub-boxes of one cell share it.
    const GridPoint c = Centre(e.box);
    GridPoint key = c;
    const int64_t cell = std::max<int64_t>(kMinSide, static_cast<int64_t>(opt.eps2 * static_cast<double>(kGridMax)));
    for (auto& v : key) v = v / cell * cell + cell / 2;
    auto it = cache.find(key);
    if (it == cache.end()) {
      const Eigen::VectorXd xc = ToUnit(key);
      std::vector<Eigen::VectorXd> xs, values;
      for (size_t i = 0; i < xs_all.size(); ++i) {
        if (((xs_all[i] - xc).cwiseAbs().array() <= reach).all()) {
          xs.push_back(xs_all[i]);
          values.push_back(cs_all[i].tail(cs_all[i].size() - 1));
        }
      }
      int index = -1;
      if (xs.size() >= (size_t{1} << k) + 1) {
        try {
          local_fits.push_back(FitAffine(xs, values, xc, reach));
          index = static_cast<int>(local_fits.size()) - 1;
        } catch (const std::invalid_argument&) {  // the points do not span the window
        }
      }
      it = cache.emplace(key, index).first;
    }
    if (it->second < 0) continue;
    const AffineFit& local = local_fits[static_cast<size_t>(it->second)];
    Eigen::VectorXd p(local.offset.size() + 1);
    p[0] = 1.0;
    p.tail(local.offset.size()) = local.At(ToUnit(c));
    e.out.centre_margin = region.WorstMargin(PolynomialRoots(p));
  }
}

}  // namespace clearance::poly::detail
