#pragma once
// Exact zero-exclusion tests for polytopes of monic polynomials on the boundary of a D region:
// edge theorem (Bartlett, Hollot & Lin, Math. Control Signals Systems 1, 1988) plus the
// value-set argument. Along a boundary piece s(w), an edge p0 + t (p1 - p0) has a root iff
// P0(w) + t P1(w) = 0 for real t in [0,1], i.e. iff the cross polynomial
// Re P0 Im P1 - Im P0 Re P1 has a real root w where t = -P0/P1 lies in [0,1].

#include <complex>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "clearance/geometry/d_region.h"

namespace clearance::poly {

// The method's D regions are the geometry module's (shared with criteria/).
using geometry::BoundaryPiece;
using geometry::DPrimitive;
using geometry::DRegion;

/// p(s(w)) as a complex polynomial in w, ascending powers, for the descending-power real
/// polynomial p of length degree+1. kLine: p(origin + direction w); kCircle: the homogenised
/// (1 - j u)^degree p(centre + radius (1 + j u)/(1 - j u)); kPoint: the constant p(centre).
/// Throws std::invalid_argument if p.size() != degree + 1.
Eigen::VectorXcd ComposeOnPiece(const Eigen::VectorXd& p, int degree, const BoundaryPiece& piece);

/// Outcome of a segment test. Plain value type.
struct SegmentCrossing {
  bool found = false;       ///< some t in [0,1] gives a root on the piece (or degenerate)
  bool degenerate = false;  ///< cross polynomial vanished identically; found is conservative
  double t = std::numeric_limits<double>::quiet_NaN();  ///< witness segment parameter
  std::complex<double> s{std::numeric_limits<double>::quiet_NaN(), 0.0};  ///< witness root
};

/// Does p_a + t (p_b - p_a), t in [0,1], have a root on the piece or its mirror image?
/// p_a, p_b: descending powers, same length, same nonzero leading coefficient (degree invariant
/// along the segment, so no root escapes to infinity). Throws std::invalid_argument otherwise.
SegmentCrossing SegmentCrossesPiece(const Eigen::VectorXd& p_a, const Eigen::VectorXd& p_b,
                                    const BoundaryPiece& piece);

/// Does some polynomial of the segment have a root on the boundary of primitive d?
SegmentCrossing SegmentCrossesBoundary(const Eigen::VectorXd& p_a, const Eigen::VectorXd& p_b,
                                       const DPrimitive& d);

/// Zero exclusion for the affine box family {p(x) : x in [0,1]^k}, given its 2^k vertex
/// polynomials (vertex v has x_i = bit i of v). Element i of the result is true when no
/// polynomial of the family has a root on the boundary of primitive i of region, so the number
/// of roots inside that primitive is the same over the whole box. Throws std::invalid_argument
/// when vertex_polys.size() != 2^k or the polynomials differ in length or leading coefficient.
std::vector<bool> BoxZeroExclusion(const std::vector<Eigen::VectorXd>& vertex_polys, int k,
                                   const DRegion& region);

/// Largest sampled ratio |dp(s)| / |p(s)| over the boundary of every primitive of region
/// (Rouche's theorem: below 1 everywhere on the boundary of a primitive, p and p + dp have the
/// same number of roots inside it). p: monic, descending, length n + 1; dp: same length with
/// dp[0] = 0. The boundary is sampled (log-spaced along lines, uniform along circles, plus the
/// points nearest each root of p), so the result is a measurement, not a bound. +inf when p
/// vanishes at a sample. Throws std::invalid_argument when the sizes differ.
double RoucheRatio(const Eigen::VectorXd& p, const Eigen::VectorXd& dp, const DRegion& region);

}  // namespace clearance::poly
