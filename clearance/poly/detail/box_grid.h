#pragma once
// Internal to the polynomial method (polynomial_method.h): the integer grid of the normalised
// parameter box and the box geometry on it. Normalised coordinates live on a grid of
// 2^kGridLevels cells per axis, so every box vertex, centre, edge midpoint and quarter point has
// exact integer coordinates (the evaluation cache key). Procedure 1 boxes are dyadic per axis
// (anisotropic splitting); Procedure 2 may cut a box at any multiple of its slicing grain
// (boundary slicing), so sides are multiples of 8 cells.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

namespace clearance::poly::detail {

constexpr int kGridLevels = 30;                         ///< grid cells per axis = 2^kGridLevels
constexpr int64_t kGridMax = int64_t{1} << kGridLevels;  ///< the normalised range 1 in cells
constexpr int64_t kMinSide = 8;            ///< a side can be halved and keep quarter points on the grid
constexpr double kResolutionSlack = 1.01;  ///< seed's 0.0313 / 0.0156 are 1/32, 1/64 rounded

/// A grid point: k integer coordinates in [0, kGridMax].
using GridPoint = std::vector<int64_t>;

/// An axis-aligned box on the grid. Plain value type.
struct IntBox {
  GridPoint lower;            ///< k, lower corner
  std::vector<int64_t> side;  ///< k, per axis, grid cells
  /// Side along axis i [cells].
  int64_t Side(size_t i) const { return side[i]; }
  /// Longest side [cells].
  int64_t MaxSide() const { return *std::max_element(side.begin(), side.end()); }
};

/// -log2 of a side as a fraction of the range, rounded down (exact for dyadic sides).
int LevelOf(int64_t side);
/// A side as a fraction of the normalised range.
double Fraction(int64_t side);
/// The side cannot be halved, or is at most eps (with the seed's rounding slack).
bool AxisAtResolution(int64_t side, double eps);
/// Every side is at resolution eps.
bool AtResolution(const IntBox& b, double eps);
/// The longest side is not smaller than eps (with the seed's rounding slack).
bool LongestSideAtLeast(const IntBox& b, double eps);
/// Normalised coordinates in [0, 1]^k of a grid point.
Eigen::VectorXd ToUnit(const GridPoint& g);
/// Vertex v of b: coordinate i at the upper face when bit i of v is set.
GridPoint Vertex(const IntBox& b, size_t v);
/// Centre of b.
GridPoint Centre(const IntBox& b);
/// Midpoint of the edge along `axis` that starts at vertex v (bit `axis` of v is 0).
GridPoint EdgeMidpoint(const IntBox& b, size_t v, size_t axis);
/// Quarter point: coordinate i at 1/4 or 3/4 of the side according to bit i of pattern.
GridPoint Quarter(const IntBox& b, size_t pattern);
/// g lies in the closed box b.
bool Contains(const IntBox& b, const GridPoint& g);
/// Bisects b along each of `axes` (2^|axes| children).
std::vector<IntBox> Split(const IntBox& b, const std::vector<size_t>& axes);
/// The axes 0 .. k-1.
std::vector<size_t> AllAxes(size_t k);
/// Interior validation patterns (Quarter), at most `count`: all-1/4, all-3/4, then alternating
/// bit patterns.
std::vector<size_t> InteriorPatterns(size_t k, int count);
/// Procedure 2 split: the axes still above eps2 whose sides are within a factor 2 of the
/// longest of them.
std::vector<size_t> LongestAxes(const IntBox& b, double eps2);
/// Boundary slicing positions: multiples of the largest power-of-two fraction of the range not
/// above eps2 / 2 (1/128 for the seed's eps2; at least 2 kMinSide cells, so a slice can be
/// halved) [cells].
int64_t SlicingGrain(double eps2);

}  // namespace clearance::poly::detail
