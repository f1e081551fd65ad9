#include "backend/stripe_slam/floor_hits.h"

#include <gtest/gtest.h>

namespace stripeslam {
namespace {

// Two frames of 12 columns: frame 0 climbs a wall at column 8, frame 1
// sees only floor.
TEST(ClearFloorHitsNextToWalls, DropsTheFloorHitsBesideAWallInTheirFrame) {
  std::vector<StripeObservation> observations(24);
  std::vector<bool> wall(24, false), floor(24, false);
  for (int i = 0; i < 24; ++i) {
    observations[i].frame = i < 12 ? 0 : 1;
    floor[i] = true;
  }
  for (int i = 8; i < 12; ++i) {
    wall[i] = true;  // above the floor band
    floor[i] = false;
  }
  ClearFloorHitsNextToWalls(observations, wall, 3, &floor);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(floor[i]) << i;
  for (int i = 5; i < 12; ++i) EXPECT_FALSE(floor[i]) << i;
  // The wall ends frame 0; frame 1's first columns are not beside it.
  for (int i = 12; i < 24; ++i) EXPECT_TRUE(floor[i]) << i;
}

TEST(ClearFloorHitsNextToWalls, ZeroMarginKeepsEveryFloorHit) {
  std::vector<StripeObservation> observations(4);
  std::vector<bool> wall = {false, true, false, false};
  std::vector<bool> floor = {true, false, true, true};
  ClearFloorHitsNextToWalls(observations, wall, 0, &floor);
  EXPECT_EQ(floor, (std::vector<bool>{true, false, true, true}));
}

}  // namespace
}  // namespace stripeslam
