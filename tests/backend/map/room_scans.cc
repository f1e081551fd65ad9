#include "tests/backend/map/room_scans.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace stripeslam {

std::vector<Wall> RectangularRoom(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}},
          {{x1, y0}, {x1, y1}},
          {{x1, y1}, {x0, y1}},
          {{x0, y1}, {x0, y0}}};
}

double DistanceToWalls(const std::vector<Wall>& walls,
                       const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Wall& wall : walls) {
    const Eigen::Vector2d ab = wall.b - wall.a;
    const double t =
        std::clamp((p - wall.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (wall.a + t * ab - p).norm());
  }
  return best;
}

MapScan SimulateLaserScan(const std::vector<Wall>& walls,
                          const SE2d& world_from_base,
                          int beams,
                          double fov_radians,
                          double max_range,
                          double range_sigma_meters,
                          unsigned seed,
                          std::vector<Eigen::Vector2d>* true_hits_in_world,
                          const Eigen::Vector2d& sensor_in_base) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, range_sigma_meters);
  MapScan scan;
  scan.world_from_base = world_from_base;
  scan.sensor_in_base = sensor_in_base;
  const Eigen::Vector2d origin = world_from_base * sensor_in_base;
  for (int k = 0; k < beams; ++k) {
    const double angle_in_base =
        -0.5 * fov_radians + fov_radians * (k + 0.5) / beams;
    const double angle = world_from_base.theta + angle_in_base;
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    double range = std::numeric_limits<double>::infinity();
    for (const Wall& wall : walls) {
      // origin + r d = a + s (b - a), solve for r >= 0, s in [0, 1].
      const Eigen::Vector2d ab = wall.b - wall.a;
      Eigen::Matrix2d m;
      m << direction, -ab;
      if (std::abs(m.determinant()) < 1e-12) continue;
      const Eigen::Vector2d rs = m.inverse() * (wall.a - origin);
      if (rs.x() > 0 && rs.y() >= 0 && rs.y() <= 1) {
        range = std::min(range, rs.x());
      }
    }
    const Eigen::Vector2d direction_in_base(std::cos(angle_in_base),
                                            std::sin(angle_in_base));
    if (range <= max_range) {
      if (true_hits_in_world) {
        true_hits_in_world->push_back(origin + range * direction);
      }
      const double measured = range + noise(random);
      scan.hits_in_base.push_back(
          (sensor_in_base + measured * direction_in_base).cast<float>());
    } else {
      scan.free_ends_in_base.push_back(
          (sensor_in_base + max_range * direction_in_base).cast<float>());
    }
  }
  return scan;
}

}  // namespace stripeslam
