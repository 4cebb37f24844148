#include "clearance/geometry/d_region.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace clearance::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void RequireFinite(double v, const char* field) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(std::string("DRegion: ") + field + " must be finite");
  }
}

}  // namespace

std::complex<double> BoundaryPiece::At(double w) const {
  switch (kind) {
    case Kind::kLine:
      return origin + direction * w;
    case Kind::kCircle: {
      const std::complex<double> j(0.0, 1.0);
      return centre + radius * (1.0 + j * w) / (1.0 - j * w);
    }
    case Kind::kPoint:
      break;
  }
  return {centre, 0.0};
}

double BoundaryPiece::Anchor() const {
  switch (kind) {
    case Kind::kLine:
      return std::numeric_limits<double>::quiet_NaN();
    case Kind::kCircle:
      return centre - radius;
    case Kind::kPoint:
      break;
  }
  return centre;
}

DPrimitive DPrimitive::HalfPlane(double sigma) {
  RequireFinite(sigma, "half-plane sigma");
  return DPrimitive(Kind::kHalfPlane, sigma, 0.0);
}

DPrimitive DPrimitive::Sector(double zeta_min) {
  RequireFinite(zeta_min, "sector zeta_min");
  if (zeta_min < 0.0 || zeta_min >= 1.0) {
    throw std::invalid_argument("DRegion: sector zeta_min must be in [0, 1)");
  }
  return DPrimitive(Kind::kSector, zeta_min, 0.0);
}

DPrimitive DPrimitive::Disk(double radius, double centre) {
  RequireFinite(radius, "disk radius");
  RequireFinite(centre, "disk centre");
  if (radius <= 0.0) throw std::invalid_argument("DRegion: disk radius must be > 0");
  return DPrimitive(Kind::kDisk, radius, centre);
}

DPrimitive DPrimitive::Band(double wn_min, double wn_max) {
  RequireFinite(wn_min, "band wn_min");
  RequireFinite(wn_max, "band wn_max");
  if (wn_min < 0.0 || wn_max <= wn_min) {
    throw std::invalid_argument("DRegion: band needs 0 <= wn_min < wn_max");
  }
  return DPrimitive(Kind::kBand, wn_min, wn_max);
}

bool DPrimitive::Contains(std::complex<double> s) const { return Margin(s) > 0.0; }

double DPrimitive::Margin(std::complex<double> s) const {
  switch (kind_) {
    case Kind::kHalfPlane:
      return -a_ - s.real();
    case Kind::kSector: {
      const double mag = std::abs(s);
      if (mag == 0.0) return 0.0;
      return -s.real() / mag - a_;
    }
    case Kind::kDisk:
      return a_ - std::abs(s - b_);
    case Kind::kBand: {
      const double mag = std::abs(s);
      return std::min(mag - a_, b_ - mag);
    }
  }
  return 0.0;
}

std::vector<BoundaryPiece> DPrimitive::Boundary() const {
  std::vector<BoundaryPiece> out;
  BoundaryPiece p;
  switch (kind_) {
    case Kind::kHalfPlane:
      p.kind = BoundaryPiece::Kind::kLine;
      p.origin = {-a_, 0.0};
      p.direction = {0.0, 1.0};
      p.w_min = -kInf;  // the whole line; the mirror image is the line itself
      out.push_back(p);
      break;
    case Kind::kSector:
      // Upper ray s = w e^{j(pi - theta)}, theta = acos(zeta_min), w >= 0.
      p.kind = BoundaryPiece::Kind::kLine;
      p.origin = {0.0, 0.0};
      p.direction = {-a_, std::sqrt(1.0 - a_ * a_)};
      p.w_min = 0.0;
      out.push_back(p);
      break;
    case Kind::kDisk:
      p.kind = BoundaryPiece::Kind::kCircle;
      p.centre = b_;
      p.radius = a_;
      out.push_back(p);
      break;
    case Kind::kBand:
      if (a_ > 0.0) {
        p.kind = BoundaryPiece::Kind::kCircle;
        p.centre = 0.0;
        p.radius = a_;
      } else {
        p.kind = BoundaryPiece::Kind::kPoint;
        p.centre = 0.0;
      }
      out.push_back(p);
      p.kind = BoundaryPiece::Kind::kCircle;
      p.centre = 0.0;
      p.radius = b_;
      out.push_back(p);
      break;
  }
  return out;
}

std::string DPrimitive::Describe() const {
  std::ostringstream os;
  switch (kind_) {
    case Kind::kHalfPlane:
      os << "Re s < " << -a_;
      break;
    case Kind::kSector:
      os << "zeta > " << a_;
      break;
    case Kind::kDisk:
      os << "|s - " << b_ << "| < " << a_;
      break;
    case Kind::kBand:
      os << a_ << " < |s| < " << b_;
      break;
  }
  return os.str();
}

DRegion DRegion::Intersect(const DRegion& other) const {
  DRegion out = *this;
  out.primitives_.insert(out.primitives_.end(), other.primitives_.begin(),
                         other.primitives_.end());
  return out;
}

bool DRegion::Contains(std::complex<double> s) const {
  return std::all_of(primitives_.begin(), primitives_.end(),
                     [&](const DPrimitive& p) { return p.Contains(s); });
}

double DRegion::Margin(std::complex<double> s) const {
  double m = kInf;
  for (const auto& p : primitives_) m = std::min(m, p.Margin(s));
  return m;
}

bool DRegion::ContainsAll(const Eigen::VectorXcd& roots) const {
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    if (!Contains(roots[i])) return false;
  }
  return true;
}

double DRegion::WorstMargin(const Eigen::VectorXcd& roots) const {
  double m = kInf;
  for (Eigen::Index i = 0; i < roots.size(); ++i) m = std::min(m, Margin(roots[i]));
  return m;
}

std::string DRegion::Describe() const {
  if (primitives_.empty()) return "C";
  std::string out;
  for (size_t i = 0; i < primitives_.size(); ++i) {
    if (i) out += " and ";
    out += primitives_[i].Describe();
  }
  return out;
}

}  // namespace clearance::geometry
