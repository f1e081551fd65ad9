#pragma once

#include "backend/output/smoothing_result.h"

#include <Eigen/Core>

#include <vector>

namespace stripeslam {

// A wall segment in world.
struct Wall {
  Eigen::Vector2d a, b;
};

// The four walls of an axis-aligned room [x0, x1] x [y0, y1].
std::vector<Wall> RectangularRoom(double x0, double y0, double x1, double y1);

// Distance from a point to the nearest wall.
double DistanceToWalls(const std::vector<Wall>& walls,
                       const Eigen::Vector2d& p);

// A 2D laser in a known world: `beams` rays spread over `fov_radians`
// centred on the robot's x axis, from a sensor `sensor_in_base`. Each ray
// that meets a wall within `max_range` is a hit (range noise of
// `range_sigma_meters`, seeded); the rest are free-only ends at max range.
// `true_hits_in_world` (optional) gets the noise-free wall points lit.
MapScan SimulateLaserScan(
    const std::vector<Wall>& walls,
    const SE2d& world_from_base,
    int beams,
    double fov_radians,
    double max_range,
    double range_sigma_meters,
    unsigned seed,
    std::vector<Eigen::Vector2d>* true_hits_in_world,
    const Eigen::Vector2d& sensor_in_base = Eigen::Vector2d::Zero());

}  // namespace stripeslam
