#pragma once
// 2-D slices of a k-parameter clearance map: which map items lie on the plane spanned by two
// parameters with the others held at given values. One set of rules for every map: the HTTP map
// endpoint (web/map_text.cc) and PolynomialResult::Slice both slice with these functions.

#include <cmath>
#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace clearance::geometry {

/// A map slice resolved against a stage's parameter names.
struct MapSlice {
  std::size_t x = 0, y = 0;          ///< indices of the map axes
  std::vector<std::size_t> others;   ///< every other parameter index, ascending
  std::vector<double> at;            ///< slice value of each parameter (NaN on the axes)
};

/// Resolves axes `x`, `y` and slice values `at` (by name) against `names`; a parameter not in
/// `at` is held at its `nominal`. Throws std::invalid_argument naming the argument ("x", "y",
/// "at") for an unknown or repeated name, an `at` on an axis, a non-finite value, or a missing
/// nominal with no `at` value.
MapSlice ResolveMapSlice(const std::vector<std::string>& names, const std::vector<double>& nominal,
                         const std::string& x, const std::string& y,
                         const std::map<std::string, double>& at);

/// How a box holds a slice value that lies on one of its faces.
enum class Faces {
  kClosed,    ///< lo <= v <= hi: boxes sharing the face both hold it (what a map draws)
  kHalfOpen,  ///< lo <= v < hi, or v <= hi on the upper face of the whole parameter box:
              ///< exactly one box of a partition holds each value
};

/// True when the box with bounds lo(k), hi(k) holds the slice value at[k] for every k in
/// `dims`; `space_hi(k)` (the upper bound of the whole parameter box) is read for kHalfOpen only.
template <typename Lo, typename Hi, typename SpaceHi>
bool HoldsSlice(const std::vector<std::size_t>& dims, const std::vector<double>& at, Lo lo, Hi hi,
                Faces faces, SpaceHi space_hi) {
  for (std::size_t k : dims) {
    const double v = at[k], a = lo(k), b = hi(k);
    if (faces == Faces::kClosed) {
      if (!(a <= v && v <= b)) return false;
    } else if (!(v >= a && (v < b || (b >= space_hi(k) && v <= b)))) {
      return false;
    }
  }
  return true;
}

/// Cell bounds of grid values `sorted` (ascending, distinct) along one axis: halfway to the
/// neighbouring values; the outer half-cells mirror the inner ones; a single value spans
/// [lo, hi] when they are finite, else is a degenerate cell.
std::vector<std::pair<double, double>> CellBounds(const std::vector<double>& sorted, double lo,
                                                  double hi);

/// The value of `values` nearest to `v` (the smaller one on a tie); `v` when `values` is empty.
double NearestValue(const std::set<double>& values, double v);

}  // namespace clearance::geometry
