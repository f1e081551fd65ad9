#pragma once

#include "frontend/geometry/se2.h"
#include "simulation/world.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace stripeslam {

// A world plus the route the robot drives through it.
struct Scene {
  std::string name;
  World world;
  // Waypoints of the route (world x, y in metres); the robot starts on the
  // first, facing the second.
  std::vector<Eigen::Vector2d> route;
  bool route_closed = false;  // a loop: driven `laps` times around
  double laps = 1.0;
  // Light level in image units (0-255) reaching an albedo-1 surface; dark
  // scenes ~60, bright ~200.
  double light_level = 150;

  SE2d StartPose() const;
};

// Names of the built-in scenes: hallway, curve, loop, rooms.
std::vector<std::string> BuiltinSceneNames();

// A built-in scene; throws InputError for an unknown name. `seed` varies
// the surface colours only, never the geometry.
Scene BuiltinScene(const std::string& name, uint64_t seed = 0);

// A floor-plan YAML file (stripe-scene/1, docs/simulation.md); throws
// InputError naming the file and line.
Scene LoadSceneFile(const std::string& path);

// A built-in name, or a path ending in .yaml/.yml.
Scene ResolveScene(const std::string& name_or_file, uint64_t seed = 0);

// Adds red patches (distractors) on some walls, seeded.
void AddDistractors(uint64_t seed, Scene* scene);

}  // namespace stripeslam
