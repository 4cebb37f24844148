#include "clearance/poly/detail/validation.h"

#include <algorithm>
#include <map>
#include <tuple>
#include <utility>

#include "clearance/poly/polynomial_roots.h"

namespace clearance::poly::detail {

ClearedValidation::ClearedValidation(const DRegion& region, const PolynomialOptions& options, size_t k,
                                     EvaluationCache& cache, BoxFits& fits, BoxOutcomes& outcomes,
                                     PolynomialResult* result, std::vector<Work>* stack)
    : region_(region),
      opt_(options),
      k_(k),
      cache_(cache),
      fits_(fits),
      outcomes_(outcomes),
      result_(result),
      stack_(stack) {}

// Unites cleared candidates that share a whole face (repeatedly: the two halves of a dyadic
// box, or a boundary slice and its neighbour), so one validation covers them (beyond seed). A
// union of boxes whose affine families are all zero-exclusion certified is certified.
std::vector<Group> ClearedValidation::Merge(std::vector<Work> cands) const {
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
bool ClearedValidation::NeedsInterior(const IntBox& box, const std::vector<Work>& parts) const {
  if (Fraction(box.MaxSide()) <= opt_.eps1 * kResolutionSlack) return false;
  for (const auto& p : parts) {
    if (!p.own || !(fits_.Error(p.fit) <= opt_.validation_affine_error)) return true;
  }
  return parts.size() > 1;  // a union is never its own fit box
}

// Evaluates the vertices, centre (and interior points) of box on the true model; true when no
// evaluated point in the closed box is outside D or undefined.
bool ClearedValidation::Validate(const IntBox& box, bool interior, EvaluatedPoint* centre) {
  bool ok = true;
  for (size_t v = 0; v < (size_t{1} << k_); ++v) ok = cache_.Get(Vertex(box, v), Purpose::kValidation).in_d && ok;
  *centre = cache_.Get(Centre(box), Purpose::kValidation);
  ok = centre->in_d && ok;
  if (interior) {
    // Points of the run already strictly inside the box (e.g. the vertices and centres of the
    // partition boxes a union covers) count as interior points: validation shares them.
    int have = cache_.CountStrictlyInside(box) - 1;  // less the centre
    const int all = 1 << k_;
    for (size_t pattern : InteriorPatterns(k_, all)) {
      if (have >= opt_.validation_interior_points) break;
      const GridPoint g = Quarter(box, pattern);
      if (cache_.Lookup(g) != nullptr) continue;  // counted in have
      ok = cache_.Get(g, Purpose::kValidationInterior).in_d && ok;
      ++have;
    }
  }
  return ok && !cache_.BadPointIn(box);
}

void ClearedValidation::ValidateGroup(const Group& g) {
  // Small candidates (beyond seed): a cleared label costs 2^k + 1 evaluations of validation;
  // certified boxes no longer than min_cleared_side eps1 lie along the D boundary and are
  // reported undetermined with the fit's (positive) centre margin instead.
  if (Fraction(g.box.MaxSide()) <= opt_.min_cleared_side * opt_.eps1 * kResolutionSlack) {
    for (const auto& p : g.parts) outcomes_.EmitWithCentre(p, BoxLabel::kUndetermined, fits_.Classify(p.box, p.fit).margin);
    return;
  }
  if (g.parts.size() == 1) {
    Cleared(g.parts[0]);
    return;
  }
  EvaluatedPoint c;
  if (Validate(g.box, NeedsInterior(g.box, g.parts), &c)) {
    double err = 0.0;
    for (const auto& p : g.parts) err = std::max(err, fits_.Error(p.fit));
    outcomes_.Emit(g.box, BoxLabel::kCleared, err, c.margin, true, true, g.parts[0].fit, false);
    return;
  }
  for (const auto& p : g.parts) ValidateGroup({p.box, {p}});  // the union failed: part by part
}

void ClearedValidation::Cleared(const Work& w) {
  EvaluatedPoint c;
  if (Validate(w.box, NeedsInterior(w.box, {w}), &c)) {
    outcomes_.Emit(w.box, BoxLabel::kCleared, fits_.Error(w.fit), c.margin, true, true, w.fit, w.own);
    return;
  }
  RejectCleared(w);
}

// A cleared candidate failed on the true model: refit it from its own points, else split it,
// else (at eps2) it is undetermined.
void ClearedValidation::RejectCleared(const Work& w) {
  ++result_->validation_failures;
  if (!w.own) {
    const int refit = fits_.FitOwn(w.box, Purpose::kValidation);  // all points are cached already
    if (refit >= 0) {
      stack_->push_back({w.box, refit, true});
      return;
    }
  }
  if (!AtResolution(w.box, opt_.eps2)) {
    for (auto& ch : Split(w.box, LongestAxes(w.box, opt_.eps2))) stack_->push_back({ch, w.fit, false});
    return;
  }
  const EvaluatedPoint* c = cache_.Lookup(Centre(w.box));
  const bool defined = c != nullptr && c->defined;
  const double fit_margin = region_.WorstMargin(PolynomialRoots(fits_.FittedPoly(w.fit, Centre(w.box))));
  outcomes_.Emit(w.box, BoxLabel::kUndetermined, fits_.Error(w.fit), defined ? c->margin : fit_margin, defined,
       false, w.fit, w.own);
}

}  // namespace clearance::poly::detail
