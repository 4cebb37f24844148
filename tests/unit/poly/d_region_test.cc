#include "clearance/geometry/d_region.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace clearance::geometry {
namespace {

using C = std::complex<double>;

TEST(DRegion, HalfPlaneMarginIsDistanceToShiftedAxis) {
  const DRegion d = DRegion::HalfPlane(0.5);
  EXPECT_TRUE(d.Contains(C(-0.6, 3.0)));
  EXPECT_FALSE(d.Contains(C(-0.4, 0.0)));
  EXPECT_NEAR(d.Margin(C(-2.0, 1.0)), 1.5, 1e-15);
  EXPECT_NEAR(d.Margin(C(1.0, 0.0)), -1.5, 1e-15);
}

TEST(DRegion, SectorMarginIsDampingExcess) {
  const DRegion d = DRegion::Sector(0.35);
  // Pole with zeta = 0.5, wn = 2: s = -1 + j sqrt(3).
  EXPECT_NEAR(d.Margin(C(-1.0, std::sqrt(3.0))), 0.15, 1e-12);
  EXPECT_TRUE(d.Contains(C(-1.0, std::sqrt(3.0))));
  EXPECT_FALSE(d.Contains(C(-0.1, 1.0)));
  EXPECT_FALSE(d.Contains(C(0.0, 0.0)));
  EXPECT_NEAR(d.Margin(C(-3.0, 0.0)), 0.65, 1e-15);  // real negative root: zeta = 1
}

TEST(DRegion, DiskAndBandMargins) {
  const DRegion disk = DRegion::Disk(2.0, -1.0);
  EXPECT_NEAR(disk.Margin(C(-1.0, 1.0)), 1.0, 1e-15);
  EXPECT_FALSE(disk.Contains(C(1.5, 0.0)));
  const DRegion band = DRegion::Band(1.0, 3.0);
  EXPECT_NEAR(band.Margin(C(0.0, 2.5)), 0.5, 1e-15);
  EXPECT_NEAR(band.Margin(C(-0.5, 0.0)), -0.5, 1e-15);
  EXPECT_FALSE(band.Contains(C(0.0, 3.5)));
}

TEST(DRegion, IntersectionMarginIsSmallestPrimitiveMargin) {
  const DRegion d = DRegion::HalfPlane(0.2).Intersect(DRegion::Disk(1.5, -1.0));
  EXPECT_EQ(d.primitives().size(), 2u);
  EXPECT_NEAR(d.Margin(C(-0.3, 0.0)), 0.1, 1e-15);
  EXPECT_NEAR(d.Margin(C(-2.3, 0.0)), 0.2, 1e-15);
  EXPECT_FALSE(d.Contains(C(-2.6, 0.0)));
  EXPECT_TRUE(DRegion().Contains(C(100.0, 0.0)));
}

TEST(DRegion, BoundaryPiecesLieOnTheBoundary) {
  const std::vector<DPrimitive> prims{DPrimitive::HalfPlane(-0.3), DPrimitive::Sector(0.6),
                                      DPrimitive::Disk(0.7, -2.0), DPrimitive::Band(0.5, 4.0),
                                      DPrimitive::Band(0.0, 2.0)};
  for (const auto& p : prims) {
    for (const auto& piece : p.Boundary()) {
      for (double w : {0.0, 0.1, 0.7, 2.0, 15.0}) {
        const C s = piece.At(w);
        EXPECT_NEAR(p.Margin(s), 0.0, 1e-12) << p.Describe() << " w=" << w;
        EXPECT_GE(s.imag(), -1e-12) << "pieces list upper halves";
      }
      if (piece.kind != BoundaryPiece::Kind::kLine) {
        EXPECT_NEAR(p.Margin(C(piece.Anchor(), 0.0)), 0.0, 1e-12);
      }
    }
  }
}

TEST(DRegion, CircleParameterisationSweepsTheUpperHalf) {
  const BoundaryPiece piece = DPrimitive::Disk(2.0, 1.0).Boundary().at(0);
  EXPECT_NEAR(std::abs(piece.At(0.0) - C(3.0, 0.0)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(piece.At(1.0) - C(1.0, 2.0)), 0.0, 1e-15);  // u = 1: angle pi/2
  EXPECT_NEAR(std::abs(piece.At(1e8) - C(-1.0, 0.0)), 0.0, 1e-7);
}

TEST(DRegion, InvalidArgumentsThrow) {
  EXPECT_THROW(DRegion::Sector(1.0), std::invalid_argument);
  EXPECT_THROW(DRegion::Sector(-0.1), std::invalid_argument);
  EXPECT_THROW(DRegion::Disk(0.0), std::invalid_argument);
  EXPECT_THROW(DRegion::Band(2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(DRegion::HalfPlane(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace clearance::geometry
