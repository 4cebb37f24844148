#include "clearance/poly/polynomial_method.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "clearance/poly/affine_fit.h"
#include "clearance/poly/polynomial_roots.h"
#include "clearance/poly/zero_exclusion.h"

namespace clearance::poly {
namespace {

// Normalised coordinates live on an integer grid of 2^kGridLevels cells per axis, so every box
// vertex, centre, edge midpoint and quarter point has exact integer coordinates (the evaluation
// cache key). Procedure 1 boxes are dyadic per axis (anisotropic splitting); Procedure 2 may cut a
// box at any multiple of its slicing grain (boundary slicing), so sides are multiples of 8 cells.
constexpr int kGridLevels = 30;
constexpr int64_t kGridMax = int64_t{1} << kGridLevels;
constexpr int64_t kMinSide = 8;            // a side can be halved and keep quarter points on the grid
constexpr double kResolutionSlack = 1.01;  // seed's 0.0313 / 0.0156 are 1/32, 1/64 rounded

using GridPoint = std::vector<int64_t>;

struct IntBox {
  GridPoint lower;
  std::vector<int64_t> side;  // per axis, grid cells
  int64_t Side(size_t i) const { return side[i]; }
  int64_t MaxSide() const { return *std::max_element(side.begin(), side.end()); }
};

// -log2 of a side as a fraction of the range, rounded down (exact for dyadic sides).
int LevelOf(int64_t side) {
  int l = 0;
  while (l < kGridLevels && (kGridMax >> (l + 1)) >= side) ++l;
  return l;
}

double Fraction(int64_t side) { return static_cast<double>(side) / static_cast<double>(kGridMax); }

bool AxisAtResolution(int64_t side, double eps) {
  return side < 2 * kMinSide || Fraction(side) <= eps * kResolutionSlack;
}

bool AtResolution(const IntBox& b, double eps) {
  return std::all_of(b.side.begin(), b.side.end(), [&](int64_t l) { return AxisAtResolution(l, eps); });
}

// The longest side is not smaller than eps (with the seed's rounding slack).
bool LongestSideAtLeast(const IntBox& b, double eps) {
  return Fraction(b.MaxSide()) * kResolutionSlack >= eps;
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
    if (v & (size_t{1} << i)) g[i] += b.Side(i);
  }
  return g;
}

GridPoint Centre(const IntBox& b) {
  GridPoint g = b.lower;
  for (size_t i = 0; i < g.size(); ++i) g[i] += b.Side(i) / 2;
  return g;
}

// Midpoint of the edge along `axis` that starts at vertex v (bit `axis` of v is 0).
GridPoint EdgeMidpoint(const IntBox& b, size_t v, size_t axis) {
  GridPoint g = Vertex(b, v);
  g[axis] += b.Side(axis) / 2;
  return g;
}

// Quarter point: coordinate i at 1/4 or 3/4 of the side according to bit i of pattern.
GridPoint Quarter(const IntBox& b, size_t pattern) {
  GridPoint g = b.lower;
  for (size_t i = 0; i < g.size(); ++i) {
    g[i] += (pattern & (size_t{1} << i)) ? 3 * (b.Side(i) / 4) : b.Side(i) / 4;
  }
  return g;
}

bool Contains(const IntBox& b, const GridPoint& g) {  // closed box
  for (size_t i = 0; i < g.size(); ++i) {
    if (g[i] < b.lower[i] || g[i] > b.lower[i] + b.Side(i)) return false;
  }
  return true;
}

// Bisects b along each of `axes` (2^|axes| children).
std::vector<IntBox> Split(const IntBox& b, const std::vector<size_t>& axes) {
  std::vector<IntBox> out;
  for (size_t c = 0; c < (size_t{1} << axes.size()); ++c) {
    IntBox child = b;
    for (size_t a = 0; a < axes.size(); ++a) {
      const size_t i = axes[a];
      child.side[i] = b.side[i] / 2;
      if (c & (size_t{1} << a)) child.lower[i] += b.side[i] / 2;
    }
    out.push_back(child);
  }
  return out;
}

std::vector<size_t> AllAxes(size_t k) {
  std::vector<size_t> a(k);
  for (size_t i = 0; i < k; ++i) a[i] = i;
  return a;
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

  /// True when an evaluated point in the closed box b is outside D or undefined.
  bool BadPointIn(const IntBox& b) const {
    return std::any_of(bad_.begin(), bad_.end(), [&](const GridPoint& g) { return Contains(b, g); });
  }

  /// Normalised coordinates of every defined evaluated point.
  std::vector<Eigen::VectorXd> DefinedUnitPoints() const {
    std::vector<Eigen::VectorXd> out;
    for (const auto& [g, index] : cache_) {
      if (result_->points[static_cast<size_t>(index)].defined) out.push_back(ToUnit(g));
    }
    return out;
  }
  /// Coefficients of every defined evaluated point (same order as DefinedUnitPoints).
  std::vector<Eigen::VectorXd> DefinedCoefficients() const {
    std::vector<Eigen::VectorXd> out;
    for (const auto& [g, index] : cache_) {
      const EvaluatedPoint& p = result_->points[static_cast<size_t>(index)];
      if (p.defined) out.push_back(p.coefficients);
    }
    return out;
  }

  /// Number of evaluated points strictly inside box b.
  int CountStrictlyInside(const IntBox& b) const {
    int n = 0;
    for (const auto& [g, index] : cache_) {
      bool in = true;
      for (size_t i = 0; i < g.size() && in; ++i) in = g[i] > b.lower[i] && g[i] < b.lower[i] + b.side[i];
      n += in ? 1 : 0;
    }
    return n;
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
      if (!p.in_d) bad_.push_back(g);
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
  std::vector<GridPoint> bad_;  // evaluated points outside D or undefined
  int degree_ = -1;
};

using Purpose = Evaluator::Purpose;

// Boundary slicing positions: multiples of the largest power-of-two fraction of the range not
// above eps2 / 2 (1/128 for the seed's eps2; at least 2 kMinSide cells, so a slice can be halved).
int64_t SlicingGrain(double eps2) {
  int64_t g = kGridMax;
  while (g > 2 * kMinSide && static_cast<double>(g) > 0.5 * eps2 * kResolutionSlack * static_cast<double>(kGridMax)) g /= 2;
  return g;
}

class Runner {
 public:
  Runner(const CoefficientFunction& f, const DRegion& region, const PolynomialOptions& o,
         PolynomialResult* result)
      : region_(region), opt_(o), result_(result), eval_(f, region, o.max_evaluations, result),
        k_(static_cast<size_t>(result->space.size())),
        // 2^(k * levels) sub-boxes per undetermined box: keep the map refinement for maps (k <= 2)
        // and one level for k = 3.
        extra_levels_(k_ <= 2 ? o.undetermined_levels : (k_ == 3 ? std::min(1, o.undetermined_levels) : 0)),
        grain_(SlicingGrain(o.eps2)) {}

  void Run() {
    struct Leaf {
      IntBox box;
      int fit;
    };
    std::vector<Leaf> leaves;
    std::vector<IntBox> queue{IntBox{GridPoint(k_, 0), std::vector<int64_t>(k_, kGridMax)}};
    // Procedure 1: adaptive partition (seed 001), splitting only the axes that need it.
    while (!queue.empty()) {
      IntBox b = queue.back();
      queue.pop_back();
      const int fit = FitOwn(b, Purpose::kPartition);
      std::vector<size_t> coarse;  // axes still above eps1
      for (size_t i = 0; i < k_; ++i) {
        if (!AxisAtResolution(b.side[i], opt_.eps1)) coarse.push_back(i);
      }
      std::vector<size_t> axes;
      if (!coarse.empty() && fit < 0) {
        axes = coarse;
      } else if (!coarse.empty() && fits_[static_cast<size_t>(fit)].error > opt_.d_eps) {
        if (!(opt_.rouche_ratio > 0.0 && FitRouche(b, fit) <= opt_.rouche_ratio)) {
          axes = opt_.anisotropic ? CurvedAxes(b, coarse) : coarse;
        }
      }
      if (axes.empty()) {
        leaves.push_back({b, fit});
      } else {
        for (auto& c : Split(b, axes)) queue.push_back(c);
      }
    }
    result_->partition_boxes = static_cast<int>(leaves.size());
    // Procedure 2: D-stability of each box of the partition.
    for (const auto& leaf : leaves) {
      if (leaf.fit < 0) {
        Emit(leaf.box, BoxLabel::kUndetermined, NaN(), -std::numeric_limits<double>::infinity(),
             false, false, -1, true);
        continue;
      }
      stack_.push_back({leaf.box, leaf.fit, true});
    }
    ProcessStack();  // all leaves at once: cleared candidates of neighbouring leaves unite
    // Points evaluated after a box was cleared (by its neighbours) may lie on its closed
    // boundary: a cleared box that contains any evaluated point outside D is examined again.
    for (bool again = opt_.validate_cleared; again;) {
      again = false;
      for (size_t e = 0; e < emitted_.size(); ++e) {
        if (emitted_[e].removed || emitted_[e].out.label != BoxLabel::kCleared) continue;
        if (!eval_.BadPointIn(emitted_[e].box)) continue;
        emitted_[e].removed = true;
        again = true;
        RejectCleared({emitted_[e].box, emitted_[e].fit, emitted_[e].own});
      }
      ProcessStack();
    }
    if (opt_.local_map_refit) RefineUndeterminedMargins();
    for (auto& e : emitted_) {
      if (!e.removed) result_->boxes.push_back(std::move(e.out));
    }
  }

 private:
  struct Work {
    IntBox box;
    int fit;
    bool own;       // fit computed from this box's own vertices and centre
    int extra = 0;  // levels below eps2 (affine fit only, for the map verdict)
  };
  struct Emitted {
    ResultBox out;
    IntBox box;
    int fit = -1;
    bool own = false;
    bool removed = false;
  };
  // Cleared candidates of one partition leaf united into a dyadic box before validation.
  struct Group {
    IntBox box;
    std::vector<Work> parts;
  };

  static double NaN() { return std::numeric_limits<double>::quiet_NaN(); }

  // Map verdict of undetermined boxes (beyond seed; no evaluations): the centre margin of an
  // undetermined box without a true centre evaluation is recomputed from a local least-squares
  // affine fit (seed 001's regression) to every evaluated point within eps1 of its centre in
  // each normalised axis, when there are at least 2^k + 1 of them spanning k dimensions. Those
  // points (refits, validation of the neighbouring cleared boxes) lie closer to the box than
  // the points of the fit that decided it.
  void RefineUndeterminedMargins() {
    const std::vector<Eigen::VectorXd> xs_all = eval_.DefinedUnitPoints();
    const std::vector<Eigen::VectorXd> cs_all = eval_.DefinedCoefficients();
    const double reach = opt_.eps1 * kResolutionSlack;
    std::map<GridPoint, int> cache;  // index into local_fits_ (-1: none) by window centre
    for (auto& e : emitted_) {
      if (e.removed || e.out.label != BoxLabel::kUndetermined || e.out.centre_margin_true || e.fit < 0) continue;
      // Window centred on the eps2 cell holding the box centre, so sub-boxes of one cell share it.
      const GridPoint c = Centre(e.box);
      GridPoint key = c;
      const int64_t cell = std::max<int64_t>(kMinSide, static_cast<int64_t>(opt_.eps2 * static_cast<double>(kGridMax)));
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
        if (xs.size() >= (size_t{1} << k_) + 1) {
          try {
            local_fits_.push_back(FitAffine(xs, values, xc, reach));
            index = static_cast<int>(local_fits_.size()) - 1;
          } catch (const std::invalid_argument&) {  // the points do not span the window
          }
        }
        it = cache.emplace(key, index).first;
      }
      if (it->second < 0) continue;
      const AffineFit& local = local_fits_[static_cast<size_t>(it->second)];
      Eigen::VectorXd p(local.offset.size() + 1);
      p[0] = 1.0;
      p.tail(local.offset.size()) = local.At(ToUnit(c));
      e.out.centre_margin = region_.WorstMargin(PolynomialRoots(p));
    }
  }

  // Examines the stack; cleared candidates are united (Merge) and validated.
  void ProcessStack() {
    while (true) {
      while (!stack_.empty()) {
        Work w = stack_.back();
        stack_.pop_back();
        Examine(w);
      }
      if (candidates_.empty()) break;
      std::vector<Group> groups = Merge(std::move(candidates_));
      candidates_.clear();
      for (const auto& g : groups) ValidateGroup(g);
    }
  }

  // Fit from the box's vertices and centre (evaluating them) plus its edge midpoints that were
  // already evaluated; -1 when a point is undefined. Least squares, seed 001 Procedure 1.
  int FitOwn(const IntBox& b, Purpose purpose) {
    std::vector<Eigen::VectorXd> xs, values;
    std::vector<GridPoint> at;
    std::vector<double> margins;
    bool all_defined = true;
    auto add = [&](const GridPoint& g) {
      const EvaluatedPoint p = eval_.Get(g, purpose);
      if (!p.defined) {
        all_defined = false;
        return;
      }
      at.push_back(g);
      margins.push_back(p.margin);
      xs.push_back(ToUnit(g));
      values.push_back(p.coefficients.tail(p.coefficients.size() - 1));
    };
    for (size_t v = 0; v < (size_t{1} << k_); ++v) add(Vertex(b, v));
    add(Centre(b));
    if (!all_defined) return -1;
    for (size_t i = 0; i < k_; ++i) {
      for (size_t v = 0; v < (size_t{1} << k_); ++v) {
        if (v & (size_t{1} << i)) continue;
        const GridPoint g = EdgeMidpoint(b, v, i);
        const EvaluatedPoint* p = eval_.Lookup(g);
        if (p == nullptr || !p->defined) continue;
        at.push_back(g);
        margins.push_back(p->margin);
        xs.push_back(ToUnit(g));
        values.push_back(p->coefficients.tail(p->coefficients.size() - 1));
      }
    }
    // Local coordinate z = (x - centre) / h with h the half of the longest side.
    const double half = 0.5 * Fraction(b.MaxSide());
    fits_.push_back(FitAffine(xs, values, ToUnit(Centre(b)), half));
    const int fit = static_cast<int>(fits_.size()) - 1;
    // Boundary shift of the fit (beyond seed): the D margin error of the fitted polynomial at
    // the fit points, divided by the margin's slope over the box (its range over those points
    // per longest side), estimates how far the fitted D boundary lies from the true one
    // [normalised units]. Infinite when the margin is flat over the box.
    double err = 0.0, lo = margins[0], hi = margins[0];
    for (size_t i = 0; i < at.size(); ++i) {
      err = std::max(err, std::abs(region_.WorstMargin(PolynomialRoots(FittedPoly(fit, at[i]))) - margins[i]));
      lo = std::min(lo, margins[i]);
      hi = std::max(hi, margins[i]);
    }
    fit_shift_.push_back(hi > lo ? err / (hi - lo) * Fraction(b.MaxSide())
                                 : (err > 0.0 ? std::numeric_limits<double>::infinity() : 0.0));
    return fit;
  }

  // Rouche check of the fit (beyond seed): the largest, over the box's evaluated fit points, of
  // max over the D boundary of |fit - true| / |true| (zero_exclusion.h RoucheRatio). Below 1 the
  // fitted polynomial has the true number of roots in every primitive at each of those points.
  double FitRouche(const IntBox& b, int fit) const {
    double worst = 0.0;
    auto check = [&](const GridPoint& g) {
      const EvaluatedPoint* p = eval_.Lookup(g);
      if (p == nullptr || !p->defined) return;
      const Eigen::VectorXd dp = FittedPoly(fit, g) - p->coefficients;
      worst = std::max(worst, RoucheRatio(p->coefficients, dp, region_));
    };
    for (size_t v = 0; v < (size_t{1} << k_); ++v) check(Vertex(b, v));
    check(Centre(b));
    for (size_t i = 0; i < k_; ++i) {
      for (size_t v = 0; v < (size_t{1} << k_); ++v) {
        if (!(v & (size_t{1} << i))) check(EdgeMidpoint(b, v, i));
      }
    }
    return worst;
  }

  // Split-axis choice for Procedure 1 (beyond seed): the relative second difference of the
  // coefficients along each axis at the midpoints of the box edges, |a(mid) - (a(v0) + a(v1))/2|
  // / scale. Returns the coarse axes where it exceeds d_eps / 2; none when only axes already at
  // eps1 are curved (the fit error cannot be reduced by splitting); all coarse axes when no axis
  // is curved (the error is a twist or interior curvature) or a midpoint is undefined.
  std::vector<size_t> CurvedAxes(const IntBox& b, const std::vector<size_t>& coarse) {
    const size_t nv = size_t{1} << k_;
    std::vector<Eigen::VectorXd> vc(nv);
    Eigen::VectorXd scale;
    for (size_t v = 0; v < nv; ++v) {
      const EvaluatedPoint* p = eval_.Lookup(Vertex(b, v));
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
        const EvaluatedPoint p = eval_.Get(EdgeMidpoint(b, v, axis), Purpose::kPartition);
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
      if (curvature(i) > 0.5 * opt_.d_eps) chosen.push_back(i);
    }
    if (undefined) return coarse;
    if (!chosen.empty()) return chosen;
    for (size_t i = 0; i < k_; ++i) {
      if (std::find(coarse.begin(), coarse.end(), i) != coarse.end()) continue;
      if (curvature(i) > 0.5 * opt_.d_eps && !undefined) return {};
    }
    return coarse;
  }

  // Procedure 2 split: the longest sides among the axes still above eps2.
  std::vector<size_t> LongestAxes(const IntBox& b) const {
    std::vector<size_t> coarse;
    int64_t max_side = 0;
    for (size_t i = 0; i < k_; ++i) {
      if (AxisAtResolution(b.side[i], opt_.eps2)) continue;
      coarse.push_back(i);
      max_side = std::max(max_side, b.side[i]);
    }
    std::vector<size_t> out;
    for (size_t i : coarse) {
      if (2 * b.side[i] > max_side) out.push_back(i);  // within a factor 2 of the longest
    }
    return out;
  }

  Eigen::VectorXd FittedPoly(int fit, const GridPoint& g) const {
    const AffineFit& f = fits_[static_cast<size_t>(fit)];
    Eigen::VectorXd p(f.offset.size() + 1);
    p[0] = 1.0;
    p.tail(f.offset.size()) = f.At(ToUnit(g));
    return p;
  }

  // The fit locates the D boundary to boundary_shift eps2 (estimated, see FitOwn).
  bool FitAccurateAtBoundary(int fit) const {
    return fit_shift_[static_cast<size_t>(fit)] <= opt_.boundary_shift * opt_.eps2;
  }

  double FitError(int fit) const { return fit >= 0 ? fits_[static_cast<size_t>(fit)].error : NaN(); }

  // Procedure 2's cond() on the affine fit: zero exclusion per primitive, then the centre roots.
  struct FitVerdict {
    bool all_clear = true;     // every primitive passes zero exclusion
    bool not_cleared = false;  // a passing primitive misses a centre root
    double margin = 0.0;       // D margin of the fitted centre polynomial
    bool Decided() const { return all_clear || not_cleared; }
  };
  FitVerdict Classify(const IntBox& b, int fit) const {
    std::vector<Eigen::VectorXd> vertex_polys;
    for (size_t v = 0; v < (size_t{1} << k_); ++v) vertex_polys.push_back(FittedPoly(fit, Vertex(b, v)));
    const std::vector<bool> clear = BoxZeroExclusion(vertex_polys, static_cast<int>(k_), region_);
    const Eigen::VectorXcd roots = PolynomialRoots(FittedPoly(fit, Centre(b)));
    FitVerdict out;
    out.margin = region_.WorstMargin(roots);
    const auto& prims = region_.primitives();
    for (size_t i = 0; i < prims.size(); ++i) {
      if (!clear[i]) {
        out.all_clear = false;
        continue;
      }
      for (Eigen::Index r = 0; r < roots.size(); ++r) {
        if (!prims[i].Contains(roots[r])) out.not_cleared = true;
      }
    }
    return out;
  }

  // The widest slab of b along `axis`, from its lower (or upper) face, that cond() decides on
  // the fit, as a multiple of the slicing grain (0 when none). Being decided is inherited by
  // sub-boxes (zero exclusion on a box covers its sub-boxes), so a bisection search finds it.
  int64_t DecidedSlab(const IntBox& b, int fit, size_t axis, bool from_lower) const {
    int64_t lo = 0, hi = b.side[axis] / grain_;  // slab of lo grains decided, of hi grains not
    while (hi - lo > 1) {
      const int64_t mid = lo + (hi - lo) / 2;
      IntBox slab = b;
      slab.side[axis] = mid * grain_;
      if (!from_lower) slab.lower[axis] += b.side[axis] - slab.side[axis];
      (Classify(slab, fit).Decided() ? lo : hi) = mid;
    }
    return lo * grain_;
  }

  // Boundary slicing (beyond seed): where a box straddles the boundary of D and its fit is
  // accurate, locate the fitted boundary with cond() itself and cut the box at it along the axis
  // that separates best (the largest decided fraction), into decided slabs (multiples of the
  // slicing grain, eps2 / 2) and the undecided rest, instead of bisecting. Empty when no axis
  // gives such a slab.
  std::vector<IntBox> SliceAtBoundary(const IntBox& b, int fit) const {
    size_t best = k_;
    double best_score = 0.0;
    int64_t best_lo = 0, best_hi = 0;
    for (size_t i = 0; i < k_; ++i) {
      const int64_t side = b.side[i];
      if (AxisAtResolution(side, opt_.eps2) || side % grain_ != 0) continue;
      const int64_t lo = DecidedSlab(b, fit, i, true);
      int64_t hi = DecidedSlab(b, fit, i, false);
      if (lo + hi > side) hi = side - lo;  // both ends decided: one cut between them
      const double score = static_cast<double>(lo + hi) / static_cast<double>(side);
      if (score > best_score) {
        best = i;
        best_score = score;
        best_lo = lo;
        best_hi = hi;
      }
    }
    if (best == k_) return {};
    std::vector<IntBox> out;
    IntBox rest = b;
    if (best_lo > 0) {
      IntBox slab = b;
      slab.side[best] = best_lo;
      out.push_back(slab);
      rest.lower[best] += best_lo;
      rest.side[best] -= best_lo;
    }
    if (best_hi > 0) {
      IntBox slab = rest;
      slab.side[best] = best_hi;
      slab.lower[best] = rest.lower[best] + rest.side[best] - best_hi;
      out.push_back(slab);
      rest.side[best] -= best_hi;
    }
    if (rest.side[best] > 0) out.push_back(rest);
    return out;
  }

  void Examine(const Work& w) {
    const FitVerdict verdict = Classify(w.box, w.fit);
    const bool all_clear = verdict.all_clear;
    const bool not_cleared = verdict.not_cleared;
    const double fit_margin = verdict.margin;
    if (w.extra > 0) {  // below eps2: the affine fit only refines the map verdict
      if (all_clear || not_cleared || w.extra >= extra_levels_) {
        Emit(w.box, BoxLabel::kUndetermined, FitError(w.fit), fit_margin, false, false, w.fit, w.own);
      } else {
        for (auto& c : Split(w.box, AllAxes(k_))) stack_.push_back({c, w.fit, false, w.extra + 1});
      }
    } else if (all_clear && !not_cleared) {
      if (opt_.validate_cleared) {
        candidates_.push_back(w);
      } else {
        EmitWithCentre(w, BoxLabel::kCleared, fit_margin);
      }
    } else if (not_cleared) {
      EmitWithCentre(w, BoxLabel::kNotCleared, fit_margin);
    } else if (!w.own && !FitAccurateAtBoundary(w.fit) && LongestSideAtLeast(w.box, opt_.eps1)) {
      const int refit = FitOwn(w.box, Purpose::kRefit);  // the box straddles the boundary: refine its fit
      if (refit >= 0) {
        stack_.push_back({w.box, refit, true});
      } else {
        for (auto& c : Split(w.box, LongestAxes(w.box))) stack_.push_back({c, w.fit, false});
      }
    } else if (!AtResolution(w.box, opt_.eps2)) {
      // Slice only on an accurate fit (a box that would be refitted is bisected: dyadic children
      // share their refit points).
      std::vector<IntBox> pieces;
      if (opt_.boundary_slicing &&
          (FitAccurateAtBoundary(w.fit) || !LongestSideAtLeast(w.box, opt_.eps1))) {
        pieces = SliceAtBoundary(w.box, w.fit);
      }
      if (pieces.empty()) pieces = Split(w.box, LongestAxes(w.box));
      for (auto& c : pieces) stack_.push_back({c, w.fit, false});
    } else if (extra_levels_ > 0) {
      for (auto& c : Split(w.box, AllAxes(k_))) stack_.push_back({c, w.fit, false, 1});
    } else {
      EmitWithCentre(w, BoxLabel::kUndetermined, fit_margin);
    }
  }

  // Unites cleared candidates that share a whole face (repeatedly: the two halves of a dyadic
  // box, or a boundary slice and its neighbour), so one validation covers them (beyond seed). A
  // union of boxes whose affine families are all zero-exclusion certified is certified.
  std::vector<Group> Merge(std::vector<Work> cands) const {
    std::vector<Group> groups;
    for (auto& w : cands) groups.push_back({w.box, {w}});
    if (!opt_.merge_cleared) return groups;
    // Key of the face of a box normal to `axis` at coordinate `at`: the box's extent in the
    // other axes.
    using Key = std::tuple<size_t, int64_t, GridPoint, std::vector<int64_t>>;
    auto face = [&](const IntBox& b, size_t axis, int64_t at) {
      GridPoint lo = b.lower;
      std::vector<int64_t> side = b.side;
      lo[axis] = 0;
      side[axis] = 0;
      return Key{axis, at, lo, side};
    };
    std::map<Key, size_t> lower_faces;  // alive group by its lower face along each axis
    std::vector<bool> alive(groups.size(), true);
    auto add = [&](size_t g) {
      for (size_t i = 0; i < k_; ++i) lower_faces[face(groups[g].box, i, groups[g].box.lower[i])] = g;
    };
    auto drop = [&](size_t g) {
      alive[g] = false;
      for (size_t i = 0; i < k_; ++i) lower_faces.erase(face(groups[g].box, i, groups[g].box.lower[i]));
    };
    for (size_t g = 0; g < groups.size(); ++g) add(g);
    for (bool merged = true; merged;) {  // passes until no two alive groups share a face
      merged = false;
      for (size_t a = 0; a < groups.size(); ++a) {
        for (size_t i = 0; i < k_ && alive[a]; ++i) {
          const IntBox& x = groups[a].box;
          auto it = lower_faces.find(face(x, i, x.lower[i] + x.side[i]));
          if (it == lower_faces.end() || it->second == a || !alive[it->second]) continue;
          const size_t b = it->second;
          Group u{x, groups[a].parts};
          u.box.side[i] += groups[b].box.side[i];
          u.parts.insert(u.parts.end(), groups[b].parts.begin(), groups[b].parts.end());
          drop(a);
          drop(b);
          groups.push_back(std::move(u));
          alive.push_back(true);
          add(groups.size() - 1);
          merged = true;
        }
      }
    }
    std::vector<Group> out;
    for (size_t g = 0; g < groups.size(); ++g) {
      if (alive[g]) out.push_back(std::move(groups[g]));
    }
    return out;
  }

  // Interior quarter points guard boxes larger than eps1 (a box of side eps1 checked at its
  // vertices and centre is sampled like the finest fit box of Procedure 1), unless every part's fit is the
  // box's own least-squares fit and its residual is at most validation_affine_error (the
  // coefficients were measured to be affine over the box to that tolerance).
  bool NeedsInterior(const IntBox& box, const std::vector<Work>& parts) const {
    if (Fraction(box.MaxSide()) <= opt_.eps1 * kResolutionSlack) return false;
    for (const auto& p : parts) {
      if (!p.own || !(FitError(p.fit) <= opt_.validation_affine_error)) return true;
    }
    return parts.size() > 1;  // a union is never its own fit box
  }

  // Evaluates the vertices, centre (and interior points) of box on the true model; true when no
  // evaluated point in the closed box is outside D or undefined.
  bool Validate(const IntBox& box, bool interior, EvaluatedPoint* centre) {
    bool ok = true;
    for (size_t v = 0; v < (size_t{1} << k_); ++v) ok = eval_.Get(Vertex(box, v), Purpose::kValidation).in_d && ok;
    *centre = eval_.Get(Centre(box), Purpose::kValidation);
    ok = centre->in_d && ok;
    if (interior) {
      // Points of the run already strictly inside the box (e.g. the vertices and centres of the
      // partition boxes a union covers) count as interior points: validation shares them.
      int have = eval_.CountStrictlyInside(box) - 1;  // less the centre
      const int all = 1 << k_;
      for (size_t pattern : InteriorPatterns(k_, all)) {
        if (have >= opt_.validation_interior_points) break;
        const GridPoint g = Quarter(box, pattern);
        if (eval_.Lookup(g) != nullptr) continue;  // counted in have
        ok = eval_.Get(g, Purpose::kValidationInterior).in_d && ok;
        ++have;
      }
    }
    return ok && !eval_.BadPointIn(box);
  }

  void ValidateGroup(const Group& g) {
    // Small candidates (beyond seed): a cleared label costs 2^k + 1 evaluations of validation;
    // certified boxes no longer than min_cleared_side eps1 lie along the D boundary and are
    // reported undetermined with the fit's (positive) centre margin instead.
    if (Fraction(g.box.MaxSide()) <= opt_.min_cleared_side * opt_.eps1 * kResolutionSlack) {
      for (const auto& p : g.parts) EmitWithCentre(p, BoxLabel::kUndetermined, Classify(p.box, p.fit).margin);
      return;
    }
    if (g.parts.size() == 1) {
      Cleared(g.parts[0]);
      return;
    }
    EvaluatedPoint c;
    if (Validate(g.box, NeedsInterior(g.box, g.parts), &c)) {
      double err = 0.0;
      for (const auto& p : g.parts) err = std::max(err, FitError(p.fit));
      Emit(g.box, BoxLabel::kCleared, err, c.margin, true, true, g.parts[0].fit, false);
      return;
    }
    for (const auto& p : g.parts) ValidateGroup({p.box, {p}});  // the union failed: part by part
  }

  void Cleared(const Work& w) {
    EvaluatedPoint c;
    if (Validate(w.box, NeedsInterior(w.box, {w}), &c)) {
      Emit(w.box, BoxLabel::kCleared, FitError(w.fit), c.margin, true, true, w.fit, w.own);
      return;
    }
    RejectCleared(w);
  }

  // A cleared candidate failed on the true model: refit it from its own points, else split it,
  // else (at eps2) it is undetermined.
  void RejectCleared(const Work& w) {
    ++result_->validation_failures;
    if (!w.own) {
      const int refit = FitOwn(w.box, Purpose::kValidation);  // all points are cached already
      if (refit >= 0) {
        stack_.push_back({w.box, refit, true});
        return;
      }
    }
    if (!AtResolution(w.box, opt_.eps2)) {
      for (auto& ch : Split(w.box, LongestAxes(w.box))) stack_.push_back({ch, w.fit, false});
      return;
    }
    const EvaluatedPoint* c = eval_.Lookup(Centre(w.box));
    const bool defined = c != nullptr && c->defined;
    const double fit_margin = region_.WorstMargin(PolynomialRoots(FittedPoly(w.fit, Centre(w.box))));
    Emit(w.box, BoxLabel::kUndetermined, FitError(w.fit), defined ? c->margin : fit_margin, defined,
         false, w.fit, w.own);
  }

  void EmitWithCentre(const Work& w, BoxLabel label, double fit_margin) {
    const EvaluatedPoint* p = eval_.Lookup(Centre(w.box));
    if (p && p->defined) {
      Emit(w.box, label, FitError(w.fit), p->margin, true, false, w.fit, w.own);
    } else {
      Emit(w.box, label, FitError(w.fit), fit_margin, false, false, w.fit, w.own);
    }
  }

  void Emit(const IntBox& b, BoxLabel label, double fit_error, double margin, bool margin_true,
            bool validated, int fit, bool own) {
    const ParameterSpace& s = result_->space;
    ResultBox out;
    GridPoint upper = b.lower;
    for (size_t i = 0; i < k_; ++i) upper[i] += b.Side(i);
    const Eigen::VectorXd range = s.upper - s.lower;
    out.lower = s.lower + ToUnit(b.lower).cwiseProduct(range);
    out.upper = s.lower + ToUnit(upper).cwiseProduct(range);
    out.label = label;
    out.centre_margin = margin;
    out.centre_margin_true = margin_true;
    out.fit_error = fit_error;
    out.levels.clear();
    out.volume_fraction = 1.0;
    for (size_t i = 0; i < k_; ++i) {
      out.levels.push_back(LevelOf(b.side[i]));
      out.volume_fraction *= Fraction(b.side[i]);
    }
    out.depth = *std::max_element(out.levels.begin(), out.levels.end());
    out.validated = validated;
    emitted_.push_back({std::move(out), b, fit, own, false});
  }

  const DRegion& region_;
  const PolynomialOptions& opt_;
  PolynomialResult* result_;
  Evaluator eval_;
  size_t k_;
  int extra_levels_;
  int64_t grain_;  // boundary slicing cuts at multiples of this many grid cells
  std::vector<AffineFit> fits_;
  std::vector<double> fit_shift_;
  std::vector<AffineFit> local_fits_;  // local map fits of RefineUndeterminedMargins  // per fit, estimated boundary shift (normalised units)
  std::vector<Work> stack_;
  std::vector<Work> candidates_;
  std::vector<Emitted> emitted_;
};

}  // namespace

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
  for (const auto& b : boxes) {
    if (b.label == label) f += b.VolumeFraction();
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
  if (!(options.rouche_ratio >= 0.0 && options.rouche_ratio < 1.0)) {
    throw std::invalid_argument("polynomial method: rouche_ratio must be in [0, 1)");
  }
  if (!(options.min_cleared_side >= 0.0)) {
    throw std::invalid_argument("polynomial method: min_cleared_side must be >= 0");
  }
  if (!(options.boundary_shift > 0.0)) {
    throw std::invalid_argument("polynomial method: boundary_shift must be > 0");
  }
  if (options.undetermined_levels < 0 || options.undetermined_levels > 4) {
    throw std::invalid_argument("polynomial method: undetermined_levels must be in 0..4");
  }
  const int max_patterns = 1 << space.size();
  if (options.validation_interior_points < 0 || options.validation_interior_points > max_patterns) {
    throw std::invalid_argument("polynomial method: validation_interior_points must be in 0..2^k");
  }
  if (!(options.validation_affine_error >= 0.0)) {
    throw std::invalid_argument("polynomial method: validation_affine_error must be >= 0");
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
