#include "backend/stripe_slam/step_alignment.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stripeslam {
namespace {

// Points every 5 mm along the segment a-b.
void AddWall(const Eigen::Vector2d& a,
             const Eigen::Vector2d& b,
             WeightedPoints2D* points) {
  const int n = static_cast<int>((b - a).norm() / 0.005);
  for (int i = 0; i <= n; ++i) {
    points->push_back({a + (b - a) * (static_cast<double>(i) / n), 1.0});
  }
}

// A corridor corner: the robot at the pivot (1, 0) saw the walls ahead
// and to its left; in the turn it sees the same corner again.
struct Corner {
  WeightedPoints2D past, stretch_seen;
  SE2d pivot{1.0, 0.0, 0.3};
  Corner() {
    AddWall({0.0, -0.3}, {1.3, -0.3}, &past);
    AddWall({1.3, -0.3}, {1.3, 1.0}, &past);
    AddWall({0.0, 0.3}, {0.7, 0.3}, &past);
    AddWall({0.7, 0.3}, {0.7, 1.0}, &past);
    // The stretch sees the far corner and the new corridor's walls.
    AddWall({0.9, -0.3}, {1.3, -0.3}, &stretch_seen);
    AddWall({1.3, -0.3}, {1.3, 0.9}, &stretch_seen);
    AddWall({0.7, 0.3}, {0.7, 0.9}, &stretch_seen);
  }
};

TEST(AlignStretchToPast, UndoesAYawErrorAboutTheLastSolvedPose) {
  const Corner corner;
  // Odometry under-turned by 8 degrees from the pivot on: the stretch's
  // points are rotated about it by -8 degrees.
  const SE2d error_about_pivot = corner.pivot *
                                 SE2d(0, 0, DegreesToRadians(-8.0)) *
                                 corner.pivot.inverse();
  const WeightedPoints2D stretch =
      TransformPoints(error_about_pivot, corner.stretch_seen);
  const StepAlignment alignment =
      AlignStretchToPast(corner.past, stretch, corner.pivot);
  ASSERT_TRUE(alignment.applied);
  EXPECT_GT(alignment.score, alignment.initial_score + 0.05);
  const SE2d residual = alignment.correction * error_about_pivot;
  EXPECT_NEAR(residual.theta, 0.0, DegreesToRadians(0.5));
  // The pivot itself stays (within the 1 cm lattice).
  EXPECT_LT((alignment.correction * corner.pivot.translation() -
             corner.pivot.translation())
                .norm(),
            0.015);
}

TEST(AlignStretchToPast, LeavesAnAlignedStretchAlone) {
  const Corner corner;
  const StepAlignment alignment =
      AlignStretchToPast(corner.past, corner.stretch_seen, corner.pivot);
  EXPECT_FALSE(alignment.applied);
  EXPECT_GT(alignment.initial_score, 0.9);
}

TEST(AlignStretchToPast, TooFewPointsMeansNoCorrection) {
  const Corner corner;
  WeightedPoints2D few(corner.stretch_seen.begin(),
                       corner.stretch_seen.begin() + 3);
  const SE2d rotated = SE2d(0, 0, 0.1);
  EXPECT_FALSE(AlignStretchToPast(
                   corner.past, TransformPoints(rotated, few), corner.pivot)
                   .applied);
}

}  // namespace
}  // namespace stripeslam
