// Map slicing rules (clearance/geometry/map_slice.h) on boxes and grids whose answers are read
// off the geometry by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "clearance/geometry/map_slice.h"

namespace clearance::geometry {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(MapSlice, ResolvesAxesAndHoldsTheOthersAtNominalOrAt) {
  const MapSlice s = ResolveMapSlice({"a", "b", "c", "d"}, {1, 2, 3, 4}, "c", "a", {{"d", 9.5}});
  EXPECT_EQ(s.x, 2u);
  EXPECT_EQ(s.y, 0u);
  EXPECT_EQ(s.others, (std::vector<std::size_t>{1, 3}));
  EXPECT_TRUE(std::isnan(s.at[0]));
  EXPECT_EQ(s.at[1], 2.0);  // nominal
  EXPECT_EQ(s.at[3], 9.5);  // given
}

TEST(MapSlice, BadArgumentsNameTheArgument) {
  const std::vector<std::string> n = {"a", "b", "c"};
  const std::vector<double> nom = {0, 0, kNaN};
  auto msg = [&](const std::string& x, const std::string& y, std::map<std::string, double> at) {
    try {
      ResolveMapSlice(n, nom, x, y, at);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(msg("z", "a", {{"c", 0}}).rfind("x: unknown parameter 'z' (stage parameters: a, b, c)", 0), 0u);
  EXPECT_EQ(msg("a", "a", {{"c", 0}}).rfind("x and y must be different", 0), 0u);
  EXPECT_EQ(msg("a", "b", {{"a", 1}}).rfind("at: 'a' is a map axis", 0), 0u);
  EXPECT_EQ(msg("a", "b", {{"c", kNaN}}).rfind("at: value of 'c' is not finite", 0), 0u);
  EXPECT_EQ(msg("a", "b", {}).rfind("at: parameter 'c' has no stored nominal", 0), 0u);
}

TEST(MapSlice, ClosedFacesHoldTheSharedFaceInBothBoxesHalfOpenInOne) {
  // Two boxes split along c at 0.5 within c in [0, 1]; a slice at c = 0.5 lies on their face.
  const std::vector<double> lower = {0.0, 0.5}, upper = {0.5, 1.0};
  const std::vector<std::size_t> dims = {2};
  auto holds = [&](int box, double c, Faces f) {
    const std::vector<double> at = {kNaN, kNaN, c};
    return HoldsSlice(
        dims, at, [&](std::size_t) { return lower[box]; }, [&](std::size_t) { return upper[box]; },
        f, [](std::size_t) { return 1.0; });
  };
  EXPECT_TRUE(holds(0, 0.5, Faces::kClosed));
  EXPECT_TRUE(holds(1, 0.5, Faces::kClosed));
  EXPECT_FALSE(holds(0, 0.5, Faces::kHalfOpen));
  EXPECT_TRUE(holds(1, 0.5, Faces::kHalfOpen));
  // The upper face of the whole box belongs to the last box; beyond it to none.
  EXPECT_TRUE(holds(1, 1.0, Faces::kHalfOpen));
  EXPECT_FALSE(holds(1, 1.0 + 1e-12, Faces::kClosed));
  EXPECT_TRUE(holds(0, 0.0, Faces::kHalfOpen));
}

TEST(MapSlice, CellBoundsAreHalfwayToTheNeighbours) {
  const auto b = CellBounds({0.0, 1.0, 3.0}, 0.0, 3.0);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0], std::make_pair(-0.5, 0.5));  // mirrors the first inner half-cell
  EXPECT_EQ(b[1], std::make_pair(0.5, 2.0));
  EXPECT_EQ(b[2], std::make_pair(2.0, 4.0));
  EXPECT_EQ(CellBounds({2.0}, -1.0, 5.0)[0], std::make_pair(-1.0, 5.0));
  EXPECT_EQ(CellBounds({2.0}, kNaN, kNaN)[0], std::make_pair(2.0, 2.0));
}

TEST(MapSlice, NearestValueTakesTheSmallerOnATie) {
  EXPECT_EQ(NearestValue({0.0, 1.0, 2.0}, 1.4), 1.0);
  EXPECT_EQ(NearestValue({0.0, 1.0, 2.0}, 1.5), 1.0);
  EXPECT_EQ(NearestValue({0.0, 1.0, 2.0}, 7.0), 2.0);
  EXPECT_EQ(NearestValue({}, 3.25), 3.25);
}

}  // namespace
}  // namespace clearance::geometry
