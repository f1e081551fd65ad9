#include "simulation/scene.h"

#include "frontend/io/atomic_file.h"
#include "frontend/io/input_error.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

namespace stripeslam {
namespace {

TEST(Scene, BuiltinsHaveWallsAndRoutesInsideThem) {
  for (const std::string& name : BuiltinSceneNames()) {
    const Scene scene = BuiltinScene(name);
    EXPECT_GE(scene.world.walls().size(), 4u) << name;
    ASSERT_GE(scene.route.size(), 2u) << name;
    // No wall crosses the route's straight legs.
    const size_t legs = scene.route.size() - (scene.route_closed ? 0 : 1);
    for (size_t k = 0; k < legs; ++k) {
      const Eigen::Vector2d a = scene.route[k];
      const Eigen::Vector2d b = scene.route[(k + 1) % scene.route.size()];
      const Eigen::Vector3d origin(a.x(), a.y(), 0.1);
      const Eigen::Vector3d direction(b.x() - a.x(), b.y() - a.y(), 0);
      const RayHit hit = scene.world.RayCast(origin, direction, 1e-9, 1.0);
      EXPECT_FALSE(hit.hit()) << name << " leg " << k;
    }
  }
  EXPECT_THROW(BuiltinScene("nowhere"), InputError);
}

TEST(Scene, RayCastFindsTheNearestWallAndTheFloor) {
  World world;
  world.AddWall({1, -1}, {1, 1}, 0.3);
  world.AddWall({2, -1}, {2, 1}, 0.3);
  const RayHit wall = world.RayCast({0, 0, 0.1}, Eigen::Vector3d(1, 0, 0));
  ASSERT_EQ(wall.surface, 0);
  EXPECT_NEAR(wall.t, 1.0, 1e-12);
  EXPECT_NEAR(wall.normal_in_world.x(), -1.0, 1e-12);
  // Over the first wall's top onto the second; steeper, the floor first.
  const RayHit over = world.RayCast({0, 0, 0.5}, Eigen::Vector3d(1, 0, -0.15));
  EXPECT_EQ(over.surface, 1);
  EXPECT_NEAR(over.point_in_world.z(), 0.2, 1e-9);
  const RayHit floor =
      world.RayCast({0, 0, 0.5}, Eigen::Vector3d(1, 0, -0.6).normalized());
  EXPECT_EQ(floor.surface, RayHit::kFloor);
  EXPECT_NEAR(floor.point_in_world.x(), 0.5 / 0.6, 1e-9);
  EXPECT_TRUE(world.Occluded({0, 0, 0.1}, {3, 0, 0.1}));
  EXPECT_FALSE(world.Occluded({0, 0, 0.1}, {0.9, 0.5, 0.1}));
}

TEST(Scene, LoadsAFloorPlanFile) {
  const std::string folder = testing::TemporaryFolder("scene-file");
  const std::string path = folder + "/plan.yaml";
  WriteFileAtomically(path,
                      "format: stripe-scene/1\n"
                      "name: flat\n"
                      "light_level: 90\n"
                      "materials:\n"
                      "  dark: {albedo: [0.1, 0.12, 0.15]}\n"
                      "walls:\n"
                      "  - {points: [[0, 0], [3, 0], [3, 2], [0, 2]], "
                      "closed: true}\n"
                      "  - {from: [1, 0], to: [1, 1], material: dark}\n"
                      "  - [2, 2, 2, 1.2]\n"
                      "boxes:\n"
                      "  - {center: [2.5, 0.5], size: [0.2, 0.2]}\n"
                      "route:\n"
                      "  waypoints: [[0.5, 0.5], [0.5, 1.5], [2.5, 1.5]]\n");
  const Scene scene = LoadSceneFile(path);
  EXPECT_EQ(scene.name, "flat");
  EXPECT_EQ(scene.world.walls().size(), 4u + 1u + 1u + 4u);
  EXPECT_DOUBLE_EQ(scene.light_level, 90);
  EXPECT_EQ(scene.route.size(), 3u);
  EXPECT_FALSE(scene.route_closed);
  EXPECT_NEAR(scene.StartPose().theta, kPi / 2, 1e-12);
  EXPECT_EQ(ResolveScene(path).world.walls().size(), 10u);

  WriteFileAtomically(path,
                      "format: stripe-scene/1\n"
                      "walls:\n"
                      "  - {from: [1, 0], to: [1, 1], material: shiny}\n"
                      "route: {waypoints: [[0, 0], [1, 1]]}\n");
  try {
    LoadSceneFile(path);
    FAIL() << "an unknown material must be rejected";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
  }
}

}  // namespace
}  // namespace stripeslam
