#pragma once
// D regions of the complex plane for eigenvalue clearance ("Gamma-stability", Ackermann, Robust
// Control, Springer 1993, ch. 2): shifted half-planes, damping sectors, disks, frequency bands and
// their intersections, each with a boundary parameterisation for zero-exclusion tests.

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace clearance::geometry {

/// One connected piece of a primitive region's boundary, parameterised by a real w such that
/// p(s(w)) is a polynomial in w for every real polynomial p. Every region here is symmetric about
/// the real axis, so a piece may list only its upper half (the lower half is the mirror image and
/// holds the conjugate roots of a real polynomial). Plain value type.
struct BoundaryPiece {
  enum class Kind {
    kLine,    ///< s = origin + direction * w, w in [w_min, +inf) (w_min = -inf: a full line)
    kCircle,  ///< Cayley (Tustin-like) map s = centre + radius (1 + j u)/(1 - j u), u real; the
              ///< point u = inf, s = centre - radius, is the piece's anchor (checked directly)
    kPoint,   ///< the single point s = centre (a circle of radius 0)
  };
  Kind kind = Kind::kLine;
  std::complex<double> origin{0.0, 0.0};     ///< kLine: s at w = 0
  std::complex<double> direction{0.0, 1.0};  ///< kLine: ds/dw
  double w_min = 0.0;                        ///< kLine: lower end of w (may be -infinity)
  double centre = 0.0;                       ///< kCircle / kPoint: real centre
  double radius = 0.0;                       ///< kCircle: radius (> 0)

  /// The boundary point at parameter w (kCircle: w is u; kPoint: the centre).
  std::complex<double> At(double w) const;
  /// A real point of the piece (kCircle: centre - radius; kPoint: centre), or NaN for kLine.
  double Anchor() const;
};

/// A single convex or annular region of the complex plane. Plain, copyable value type.
class DPrimitive {
 public:
  enum class Kind {
    kHalfPlane,  ///< Re s < -sigma
    kSector,     ///< damping zeta = -Re s / |s| > zeta_min (s != 0)
    kDisk,       ///< |s - centre| < radius (centre real)
    kBand,       ///< natural frequency wn_min < |s| < wn_max (between two circles)
  };

  /// Re s < -sigma [sigma in 1/s, may be negative]. Throws std::invalid_argument if not finite.
  static DPrimitive HalfPlane(double sigma);
  /// zeta > zeta_min; throws std::invalid_argument unless 0 <= zeta_min < 1.
  static DPrimitive Sector(double zeta_min);
  /// |s - centre| < radius [rad/s]; throws std::invalid_argument unless radius > 0, both finite.
  static DPrimitive Disk(double radius, double centre = 0.0);
  /// wn_min < |s| < wn_max [rad/s]; throws std::invalid_argument unless 0 <= wn_min < wn_max.
  static DPrimitive Band(double wn_min, double wn_max);

  /// True when s is strictly inside the region.
  bool Contains(std::complex<double> s) const;
  /// Signed margin in the region's own units, positive inside: half-plane -sigma - Re s [1/s];
  /// sector zeta(s) - zeta_min [-] (0 at s = 0); disk radius - |s - centre| [rad/s];
  /// band min(|s| - wn_min, wn_max - |s|) [rad/s].
  double Margin(std::complex<double> s) const;
  /// Boundary pieces (upper halves); together with their mirror images they form the boundary.
  std::vector<BoundaryPiece> Boundary() const;
  /// A short human-readable description, e.g. "Re s < -0.5".
  std::string Describe() const;

  /// Which kind of region this is.
  Kind kind() const { return kind_; }
  /// The two defining numbers (sigma | zeta_min,- | radius,centre | wn_min,wn_max).
  double a() const { return a_; }
  /// See a().
  double b() const { return b_; }

 private:
  DPrimitive(Kind kind, double a, double b) : kind_(kind), a_(a), b_(b) {}
  Kind kind_;
  double a_;
  double b_;
};

/// An intersection of primitives (the empty intersection is the whole plane). Copyable value.
class DRegion {
 public:
  /// The whole complex plane (no constraint).
  DRegion() = default;
  /// A region made of one primitive.
  explicit DRegion(DPrimitive primitive) : primitives_{primitive} {}

  /// Re s < -sigma. Throws as DPrimitive::HalfPlane.
  static DRegion HalfPlane(double sigma) { return DRegion(DPrimitive::HalfPlane(sigma)); }
  /// zeta > zeta_min. Throws as DPrimitive::Sector.
  static DRegion Sector(double zeta_min) { return DRegion(DPrimitive::Sector(zeta_min)); }
  /// |s - centre| < radius. Throws as DPrimitive::Disk.
  static DRegion Disk(double radius, double centre = 0.0) {
    return DRegion(DPrimitive::Disk(radius, centre));
  }
  /// wn_min < |s| < wn_max. Throws as DPrimitive::Band.
  static DRegion Band(double wn_min, double wn_max) {
    return DRegion(DPrimitive::Band(wn_min, wn_max));
  }

  /// The intersection of this region and other.
  DRegion Intersect(const DRegion& other) const;

  /// True when s is strictly inside every primitive.
  bool Contains(std::complex<double> s) const;
  /// The smallest primitive margin at s (each in its own units; positive inside). +inf if empty.
  double Margin(std::complex<double> s) const;
  /// True when every root is inside.
  bool ContainsAll(const Eigen::VectorXcd& roots) const;
  /// Margin of the worst root (min over roots of Margin); +inf for no roots.
  double WorstMargin(const Eigen::VectorXcd& roots) const;
  /// "Re s < -0.5 and zeta > 0.3"; "C" for the whole plane.
  std::string Describe() const;

  /// The primitives whose intersection this is.
  const std::vector<DPrimitive>& primitives() const { return primitives_; }

 private:
  std::vector<DPrimitive> primitives_;
};

}  // namespace clearance::geometry
