#include "backend/map/stripe_map_points.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stripeslam {
namespace {

TEST(StripeMapPoints, FloorBelowAndAmbiguousBandStayOutOfTheWalls) {
  const StripeMapPointOptions options;
  MapScan scan;
  struct Case {
    double z;
    StripePointUse expected;
  };
  const Case cases[] = {
      {0.0, StripePointUse::kFreeEnd},
      {options.max_floor_height_meters, StripePointUse::kFreeEnd},
      {-0.05, StripePointUse::kFreeEnd},  // below the floor: not a wall
      {0.5 * (options.max_floor_height_meters +
              options.min_obstacle_height_meters),
       StripePointUse::kIgnored},
      {options.min_obstacle_height_meters + 1e-6, StripePointUse::kHit},
      {0.2, StripePointUse::kHit},
      {std::nan(""), StripePointUse::kIgnored},
  };
  int hits = 0, free_ends = 0;
  for (const Case& c : cases) {
    EXPECT_EQ(AddStripePoint(Eigen::Vector3d(0.5, -0.25, c.z), options, &scan),
              c.expected)
        << "z = " << c.z;
    hits += c.expected == StripePointUse::kHit;
    free_ends += c.expected == StripePointUse::kFreeEnd;
  }
  ASSERT_EQ(static_cast<int>(scan.hits_in_base.size()), hits);
  ASSERT_EQ(static_cast<int>(scan.free_ends_in_base.size()), free_ends);
  EXPECT_EQ(scan.hits_in_base[0], Eigen::Vector2f(0.5f, -0.25f));
  EXPECT_TRUE(scan.points_in_base.empty());
  EXPECT_LT(options.max_floor_height_meters,
            options.min_obstacle_height_meters);
}

}  // namespace
}  // namespace stripeslam
