#include "clearance/poly/detail/box_grid.h"

#include <algorithm>

namespace clearance::poly::detail {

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

std::vector<size_t> LongestAxes(const IntBox& b, double eps2) {
  const size_t k = b.side.size();
  std::vector<size_t> coarse;
  int64_t max_side = 0;
  for (size_t i = 0; i < k; ++i) {
    if (AxisAtResolution(b.side[i], eps2)) continue;
    coarse.push_back(i);
    max_side = std::max(max_side, b.side[i]);
  }
  std::vector<size_t> out;
  for (size_t i : coarse) {
    if (2 * b.side[i] > max_side) out.push_back(i);  // within a factor 2 of the longest
  }
  return out;
}

int64_t SlicingGrain(double eps2) {
  int64_t g = kGridMax;
  while (g > 2 * kMinSide && static_cast<double>(g) > 0.5 * eps2 * kResolutionSlack * static_cast<double>(kGridMax)) g /= 2;
  return g;
}

}  // namespace clearance::poly::detail
