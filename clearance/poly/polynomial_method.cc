#include "clearance/poly/polynomial_method.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>

#include "clearance/poly/affine_fit.h"
#include "clearance/poly/polynomial_roots.h"
#include "clearance/poly/zero_exclusion.h"

namespace clearance::poly {
namespace {

// Normalised coordinates live on a dyadic grid of 2^kGridLevels cells per axis, so every box
// vertex, centre and quarter point has exact integer coordinates (the evaluation cache key).
constexpr int kGridLevels = 30;
constexpr int64_t kGridMax = int64_t{1} << kGridLevels;
constexpr int kMaxLevel = kGridLevels - 2;  // quarter points must stay on the grid
constexpr double kResolutionSlack = 1.01;   // seed's 0.0313 / 0.0156 are 1/32, 1/64 rounded

using GridPoint = std::vector<int64_t>;

struct IntBox {
  GridPoint lower;
  int level = 0;
  int64_t Side() const { return kGridMax >> level; }
};

bool AtResolution(int level, double eps) {
  return level >= kMaxLevel || std::ldexp(1.0, -level) <= eps * kResolutionSlack;
}

Eigen::VectorXd ToUnit(const GridPoint& g) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(g.size()));
  for (size_t i = 0; i < g.size(); ++i) {
    x[static_cast<Eigen::Index>(i)] = static_cast<double>(g[i]) / static_cast<double>(kGridMax);
  }
  return x;
}

GridPoint Vertex(const IntBox& b, size_t v) {
  GridPoint g = b.lower;
  for (size_t i = 0; i < g.size(); ++i) {
    if (v & (size_t{1} << i)) g[i] += b.Side();
  }
  return g;
}

GridPoint Centre(const IntBox& b) {
  GridPoint g = b.lower;
  for (auto& c : g) c += b.Side() / 2;
  return g;
}

// Quarter point: coordinate i at 1/4 or 3/4 of the side according to bit i of pattern.
GridPoint Quarter(const IntBox& b, size_t pattern) {
  GridPoint g = b.lower;
  for (size_t i = 0; i < g.size(); ++i) {
    g[i] += (pattern & (size_t{1} << i)) ? 3 * (b.Side() / 4) : b.Side() / 4;
  }
  return g;
}

std::vector<IntBox> Children(const IntBox& b) {
  const size_t k = b.lower.size();
  std::vector<IntBox> out;
  const int64_t half = b.Side() / 2;
  for (size_t c = 0; c < (size_t{1} << k); ++c) {
    IntBox child{b.lower, b.level + 1};
    for (size_t i = 0; i < k; ++i) {
      if (c & (size_t{1} << i)) child.lower[i] += half;
    }
    out.push_back(child);
  }
  return out;
}

// Interior validation patterns: all-1/4, all-3/4, then alternating bit patterns.
std::vector<size_t> InteriorPatterns(size_t k, int count) {
  const size_t all = (size_t{1} << k) - 1;
  std::vector<size_t> order{0, all};
  size_t alt = 0;
  for (size_t i = 0; i < k; i += 2) alt |= size_t{1} << i;
  order.push_back(alt);
  order.push_back(all & ~alt);
  for (size_t p = 1; p < all; ++p) order.push_back(p);
  std::vector<size_t> out;
  for (size_t p : order) {
    if (static_cast<int>(out.size()) >= count) break;
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  }
  return out;
}

// Evaluates the coefficient function at most once per grid point.
class Evaluator {
 public:
  Evaluator(const CoefficientFunction& f, const DRegion& region, int budget,
            PolynomialResult* result)
      : f_(f), region_(region), budget_(budget), result_(result) {}

  // Why a point is first asked for (the evaluation counters of PolynomialResult).
  enum class Purpose { kPartition, kRefit, kValidation, kValidationInterior };

  EvaluatedPoint Get(const GridPoint& g, Purpose purpose) {
    const bool for_validation = purpose == Purpose::kValidation || purpose == Purpose::kValidationInterior;
    auto it = cache_.find(g);
    if (it != cache_.end()) return result_->points[it->second];
    EvaluatedPoint p;
    const ParameterSpace& s = result_->space;
    p.params = s.lower + ToUnit(g).cwiseProduct(s.upper - s.lower);
    p.for_validation = for_validation;
    p.margin = -std::numeric_limits<double>::infinity();
    if (result_->evaluations >= budget_) {
      result_->budget_exhausted = true;
      return Store(g, std::move(p), /*counted=*/false, purpose);
    }
    Eigen::VectorXd c;
    bool ok = true;
    try {
      c = f_(p.params);
    } catch (const std::domain_error&) {
      ok = false;
    }
    if (ok && (c.size() < 2 || !c.allFinite() || c[0] == 0.0)) ok = false;
    if (ok) {
      c /= c[0];
      if (degree_ < 0) degree_ = static_cast<int>(c.size()) - 1;
      if (c.size() != degree_ + 1) {
        throw std::runtime_error("polynomial method: coefficient function changed degree");
      }
      p.coefficients = c;
      p.defined = true;
      const Eigen::VectorXcd roots = PolynomialRoots(c);
      p.in_d = region_.ContainsAll(roots);
      p.margin = region_.WorstMargin(roots);
    }
    return Store(g, std::move(p), /*counted=*/true, purpose);
  }

  const EvaluatedPoint* Lookup(const GridPoint& g) const {
    auto it = cache_.find(g);
    return it == cache_.end() ? nullptr : &result_->points[it->second];
  }

  int degree() const { return degree_; }

 private:
  EvaluatedPoint Store(const GridPoint& g, EvaluatedPoint p, bool counted, Purpose purpose) {
    if (counted) {
      ++result_->evaluations;
      if (p.for_validation) {
        ++result_->validation_evaluations;
        if (purpose == Purpose::kValidationInterior) ++result_->validation_interior_evaluations;
      } else {
        ++result_->fit_evaluations;
        if (purpose == Purpose::kRefit) ++result_->refit_evaluations;
      }
      result_->points.push_back(std::move(p));
      cache_[g] = static_cast<int>(result_->points.size()) - 1;
      return result_->points.back();
    }
    return p;  // budget exhausted: undefined, not stored in the result
  }

  const CoefficientFunction& f_;
  const DRegion& region_;
  int budget_;
  PolynomialResult* result_;
  std::map<GridPoint, int> cache_;
  int degree_ = -1;
};

using Purpose = Evaluator::Purpose;

class Runner {
 public:
  Runner(const CoefficientFunction& f, const DRegion& region, const PolynomialOptions& o,
         PolynomialResult* result)
      : region_(region), opt_(o), result_(result), eval_(f, region, o.max_evaluations, result),
        k_(static_cast<size_t>(result->space.size())),
        // 2^(k * levels) sub-boxes per undetermined box: keep the map refinement for maps (k <= 2)
        // and one level for k = 3.
        extra_levels_(k_ <= 2 ? o.undetermined_levels : (k_ == 3 ? std::min(1, o.undetermined_levels) : 0)) {}

  void Run() {
    struct Leaf {
      IntBox box;
      int fit;
    };
    std::vector<Leaf> leaves;
    std::vector<IntBox> queue{IntBox{GridPoint(k_, 0), 0}};
    // Procedure 1: adaptive partition.
    while (!queue.empty()) {
      IntBox b = queue.back();
      queue.pop_back();
      const int fit = FitOwn(b, Purpose::kPartition);
      const bool fine = AtResolution(b.level, opt_.eps1);
      if (fit < 0 && !fine) {
        for (auto& c : Children(b)) queue.push_back(c);
      } else if (fit >= 0 && fits_[static_cast<size_t>(fit)].error > opt_.d_eps && !fine) {
        for (auto& c : Children(b)) queue.push_back(c);
      } else {
        leaves.push_back({b, fit});
      }
    }
    result_->partition_boxes = static_cast<int>(leaves.size());
    // Procedure 2: D-stability of each box of the partition.
    for (const auto& leaf : leaves) {
      if (leaf.fit < 0) {
        Emit(leaf.box, BoxLabel::kUndetermined, -1, -std::numeric_limits<double>::infinity(),
             false, false);
        continue;
      }
      stack_.push_back({leaf.box, leaf.fit, true});
      while (!stack_.empty()) {
        Work w = stack_.back();
        stack_.pop_back();
        Examine(w);
      }
    }
  }

 private:
  struct Work {
    IntBox box;
    int fit;
    bool own;       // fit computed from this box's own vertices and centre
    int extra = 0;  // levels below eps2 (affine fit only, for the map verdict)
  };

  // Fit from the box's vertices and centre (evaluating them); -1 when a point is undefined.
  int FitOwn(const IntBox& b, Purpose purpose) {
    std::vector<Eigen::VectorXd> xs, values;
    bool all_defined = true;
    auto add = [&](const GridPoint& g) {
      const EvaluatedPoint p = eval_.Get(g, purpose);
      if (!p.defined) {
        all_defined = false;
        return;
      }
      xs.push_back(ToUnit(g));
      values.push_back(p.coefficients.tail(p.coefficients.size() - 1));
    };
    for (size_t v = 0; v < (size_t{1} << k_); ++v) add(Vertex(b, v));
    add(Centre(b));
    if (!all_defined) return -1;
    fits_.push_back(FitAffine(xs, values, ToUnit(Centre(b)),
                              0.5 * static_cast<double>(b.Side()) / static_cast<double>(kGridMax)));
    return static_cast<int>(fits_.size()) - 1;
  }

  Eigen::VectorXd FittedPoly(int fit, const GridPoint& g) const {
    const AffineFit& f = fits_[static_cast<size_t>(fit)];
    Eigen::VectorXd p(f.offset.size() + 1);
    p[0] = 1.0;
    p.tail(f.offset.size()) = f.At(ToUnit(g));
    return p;
  }

  void Examine(const Work& w) {
    std::vector<Eigen::VectorXd> vertex_polys;
    for (size_t v = 0; v < (size_t{1} << k_); ++v) vertex_polys.push_back(FittedPoly(w.fit, Vertex(w.box, v)));
    const std::vector<bool> clear = BoxZeroExclusion(vertex_polys, static_cast<int>(k_), region_);
    const GridPoint centre = Centre(w.box);
    const Eigen::VectorXcd roots = PolynomialRoots(FittedPoly(w.fit, centre));
    const double fit_margin = region_.WorstMargin(roots);
    bool all_clear = true;
    bool not_cleared = false;
    const auto& prims = region_.primitives();
    for (size_t i = 0; i < prims.size(); ++i) {
      if (!clear[i]) {
        all_clear = false;
        continue;
      }
      for (Eigen::Index r = 0; r < roots.size(); ++r) {
        if (!prims[i].Contains(roots[r])) not_cleared = true;
      }
    }
    if (w.extra > 0) {  // below eps2: the affine fit only refines the map verdict
      if (all_clear || not_cleared || w.extra >= extra_levels_) {
        Emit(w.box, BoxLabel::kUndetermined, w.fit, fit_margin, false, false);
      } else {
        for (auto& c : Children(w.box)) stack_.push_back({c, w.fit, false, w.extra + 1});
      }
    } else if (all_clear && !not_cleared) {
      Cleared(w, fit_margin);
    } else if (not_cleared) {
      EmitWithCentre(w, BoxLabel::kNotCleared, fit_margin);
    } else if (!w.own && fits_[static_cast<size_t>(w.fit)].error > opt_.boundary_d_eps &&
               std::ldexp(1.0, -w.box.level) * kResolutionSlack >= opt_.eps1) {
      const int refit = FitOwn(w.box, Purpose::kRefit);  // the box straddles the boundary: refine its fit
      if (refit >= 0) {
        stack_.push_back({w.box, refit, true});
      } else {
        for (auto& c : Children(w.box)) stack_.push_back({c, w.fit, false});
      }
    } else if (!AtResolution(w.box.level, opt_.eps2)) {
      for (auto& c : Children(w.box)) stack_.push_back({c, w.fit, false});
    } else if (extra_levels_ > 0) {
      for (auto& c : Children(w.box)) stack_.push_back({c, w.fit, false, 1});
    } else {
      EmitWithCentre(w, BoxLabel::kUndetermined, fit_margin);
    }
  }

  void Cleared(const Work& w, double fit_margin) {
    if (!opt_.validate_cleared) {
      EmitWithCentre(w, BoxLabel::kCleared, fit_margin);
      return;
    }
    bool ok = true;
    for (size_t v = 0; v < (size_t{1} << k_); ++v) ok = eval_.Get(Vertex(w.box, v), Purpose::kValidation).in_d && ok;
    const EvaluatedPoint c = eval_.Get(Centre(w.box), Purpose::kValidation);
    const double centre_margin = c.margin;
    ok = c.in_d && ok;
    // Boxes below eps1 are already sampled at least as densely as the partition's finest level;
    // the interior points guard the larger boxes, where the affine fit spans more curvature.
    const bool large = std::ldexp(1.0, -w.box.level) * kResolutionSlack >= opt_.eps1;
    for (size_t pattern : InteriorPatterns(k_, large ? opt_.validation_interior_points : 0)) {
      ok = eval_.Get(Quarter(w.box, pattern), Purpose::kValidationInterior).in_d && ok;
    }
    if (ok) {
      Emit(w.box, BoxLabel::kCleared, w.fit, centre_margin, true, true);
      return;
    }
    ++result_->validation_failures;
    if (!w.own) {
      const int refit = FitOwn(w.box, Purpose::kValidation);  // all points are cached already
      if (refit >= 0) {
        stack_.push_back({w.box, refit, true});
        return;
      }
    }
    if (!AtResolution(w.box.level, opt_.eps2)) {
      for (auto& ch : Children(w.box)) stack_.push_back({ch, w.fit, false});
    } else {
      Emit(w.box, BoxLabel::kUndetermined, w.fit, c.defined ? centre_margin : fit_margin, c.defined,
           false);
    }
  }

  void EmitWithCentre(const Work& w, BoxLabel label, double fit_margin) {
    const EvaluatedPoint* p = eval_.Lookup(Centre(w.box));
    if (p && p->defined) {
      Emit(w.box, label, w.fit, p->margin, true, false);
    } else {
      Emit(w.box, label, w.fit, fit_margin, false, false);
    }
  }

  void Emit(const IntBox& b, BoxLabel label, int fit, double margin, bool margin_true,
            bool validated) {
    const ParameterSpace& s = result_->space;
    ResultBox out;
    GridPoint upper = b.lower;
    for (auto& u : upper) u += b.Side();
    const Eigen::VectorXd range = s.upper - s.lower;
    out.lower = s.lower + ToUnit(b.lower).cwiseProduct(range);
    out.upper = s.lower + ToUnit(upper).cwiseProduct(range);
    out.label = label;
    out.centre_margin = margin;
    out.centre_margin_true = margin_true;
    out.fit_error = fit >= 0 ? fits_[static_cast<size_t>(fit)].error
                             : std::numeric_limits<double>::quiet_NaN();
    out.depth = b.level;
    out.validated = validated;
    result_->boxes.push_back(out);
  }

  const DRegion& region_;
  const PolynomialOptions& opt_;
  PolynomialResult* result_;
  Evaluator eval_;
  size_t k_;
  int extra_levels_;
  std::vector<AffineFit> fits_;
  std::vector<Work> stack_;
};

}  // namespace

const char* ToString(BoxLabel label) {
  switch (label) {
    case BoxLabel::kCleared:
      return "cleared";
    case BoxLabel::kNotCleared:
      return "not_cleared";
    case BoxLabel::kUndetermined:
      break;
  }
  return "undetermined";
}

void ParameterSpace::Validate() {
  const Eigen::Index k = lower.size();
  if (k < 1 || k > 10) throw std::invalid_argument("ParameterSpace: lower: need 1..10 parameters");
  if (upper.size() != k) throw std::invalid_argument("ParameterSpace: upper: size differs from lower");
  if (names.empty()) {
    for (Eigen::Index i = 0; i < k; ++i) names.push_back("p" + std::to_string(i));
  }
  if (static_cast<Eigen::Index>(names.size()) != k) {
    throw std::invalid_argument("ParameterSpace: names: size differs from lower");
  }
  for (Eigen::Index i = 0; i < k; ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(lower[i] < upper[i])) {
      throw std::invalid_argument("ParameterSpace: bounds of '" + names[static_cast<size_t>(i)] +
                                  "' must be finite with lower < upper");
    }
  }
}

double PolynomialResult::Fraction(BoxLabel label) const {
  double f = 0.0;
  const int k = space.size();
  for (const auto& b : boxes) {
    if (b.label == label) f += std::ldexp(1.0, -k * b.depth);
  }
  return f;
}

const ResultBox* PolynomialResult::Find(const Eigen::VectorXd& params) const {
  if (params.size() != space.lower.size()) return nullptr;
  for (Eigen::Index i = 0; i < params.size(); ++i) {
    if (params[i] < space.lower[i] || params[i] > space.upper[i]) return nullptr;
  }
  for (const auto& b : boxes) {
    bool in = true;
    for (Eigen::Index i = 0; i < params.size() && in; ++i) {
      const bool top = b.upper[i] >= space.upper[i];
      in = params[i] >= b.lower[i] && (params[i] < b.upper[i] || (top && params[i] <= b.upper[i]));
    }
    if (in) return &b;
  }
  return nullptr;
}

std::vector<ResultBox> PolynomialResult::Slice(int axis_x, int axis_y,
                                               const Eigen::VectorXd& at) const {
  const int k = space.size();
  if (axis_x < 0 || axis_x >= k || axis_y < 0 || axis_y >= k || axis_x == axis_y) {
    throw std::out_of_range("PolynomialResult::Slice: bad axis");
  }
  if (at.size() != k) throw std::invalid_argument("PolynomialResult::Slice: at has the wrong size");
  std::vector<ResultBox> out;
  for (const auto& b : boxes) {
    bool in = true;
    for (int i = 0; i < k && in; ++i) {
      if (i == axis_x || i == axis_y) continue;
      const bool top = b.upper[i] >= space.upper[i];
      in = at[i] >= b.lower[i] && (at[i] < b.upper[i] || (top && at[i] <= b.upper[i]));
    }
    if (in) out.push_back(b);
  }
  return out;
}

PolynomialResult RunPolynomialMethod(const CoefficientFunction& coefficients, ParameterSpace space,
                                     const DRegion& region, const PolynomialOptions& options) {
  space.Validate();
  if (!coefficients) throw std::invalid_argument("polynomial method: coefficients: empty function");
  if (!(options.eps1 > 0.0 && options.eps1 <= 1.0)) {
    throw std::invalid_argument("polynomial method: eps1 must be in (0, 1]");
  }
  if (!(options.eps2 > 0.0 && options.eps2 <= 1.0)) {
    throw std::invalid_argument("polynomial method: eps2 must be in (0, 1]");
  }
  if (!(options.d_eps > 0.0)) throw std::invalid_argument("polynomial method: d_eps must be > 0");
  if (!(options.boundary_d_eps > 0.0)) {
    throw std::invalid_argument("polynomial method: boundary_d_eps must be > 0");
  }
  if (options.undetermined_levels < 0 || options.undetermined_levels > 4) {
    throw std::invalid_argument("polynomial method: undetermined_levels must be in 0..4");
  }
  const int max_patterns = 1 << space.size();
  if (options.validation_interior_points < 0 || options.validation_interior_points > max_patterns) {
    throw std::invalid_argument("polynomial method: validation_interior_points must be in 0..2^k");
  }
  if (options.max_evaluations < 1) {
    throw std::invalid_argument("polynomial method: max_evaluations must be >= 1");
  }
  PolynomialResult result;
  result.space = space;
  Runner(coefficients, region, options, &result).Run();
  return result;
}

}  // namespace clearance::poly
