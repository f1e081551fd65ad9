#include "simulation/world.h"

#include "simulation/random.h"

#include <cmath>

namespace stripeslam {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Smooth value noise in [-1, 1]: seeded lattice values, bilinear with a
// smoothstep blend.
double ValueNoise(uint64_t key, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int64_t ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy);
  const auto lattice = [key](int64_t i, int64_t j) {
    const uint64_t h = HashCombine(HashCombine(key, static_cast<uint64_t>(i)),
                                   static_cast<uint64_t>(j));
    return 2.0 * HashToUnit(h) - 1.0;
  };
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const double a = lattice(ix, iy), b = lattice(ix + 1, iy);
  const double c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
  return (a + (b - a) * sx) * (1 - sy) + (c + (d - c) * sx) * sy;
}

}  // namespace

World::World() { materials_.push_back(Material()); }

int World::AddMaterial(const Material& material) {
  materials_.push_back(material);
  return static_cast<int>(materials_.size()) - 1;
}

void World::AddWall(const Eigen::Vector2d& a,
                    const Eigen::Vector2d& b,
                    double height_meters,
                    int material) {
  if ((b - a).norm() < 1e-9) return;
  walls_.push_back({a, b, height_meters, material});
}

void World::AddPolyline(const std::vector<Eigen::Vector2d>& points,
                        bool closed,
                        double height_meters,
                        int material) {
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    AddWall(points[i], points[i + 1], height_meters, material);
  }
  if (closed && points.size() > 2) {
    AddWall(points.back(), points.front(), height_meters, material);
  }
}

void World::AddBox(const Eigen::Vector2d& center,
                   const Eigen::Vector2d& size,
                   double yaw_radians,
                   double height_meters,
                   int material) {
  const double c = std::cos(yaw_radians), s = std::sin(yaw_radians);
  std::vector<Eigen::Vector2d> corners;
  for (const auto& [sx, sy] :
       {std::pair<double, double>{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}) {
    const Eigen::Vector2d local(0.5 * sx * size.x(), 0.5 * sy * size.y());
    corners.push_back(center + Eigen::Vector2d(c * local.x() - s * local.y(),
                                               s * local.x() + c * local.y()));
  }
  AddPolyline(corners, true, height_meters, material);
}

RayHit World::RayCast(const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& direction,
                      double min_t,
                      double max_t) const {
  RayHit best;
  best.t = max_t;
  const Eigen::Vector2d o2 = origin.head<2>();
  const Eigen::Vector2d d2 = direction.head<2>();
  // Floor first: it bounds the search for the walls.
  if (direction.z() < 0 && origin.z() > 0) {
    const double t = -origin.z() / direction.z();
    if (t > min_t && t < best.t) {
      best.t = t;
      best.surface = RayHit::kFloor;
    }
  }
  for (size_t i = 0; i < walls_.size(); ++i) {
    const Wall& wall = walls_[i];
    const Eigen::Vector2d e = wall.b - wall.a;
    const double denominator = Cross(d2, e);
    if (std::abs(denominator) < 1e-12) continue;
    const Eigen::Vector2d w = wall.a - o2;
    const double t = Cross(w, e) / denominator;
    if (t <= min_t || t >= best.t) continue;
    const double s = Cross(w, d2) / denominator;
    if (s < 0 || s > 1) continue;
    const double z = origin.z() + t * direction.z();
    if (z < 0 || z > wall.height_meters) continue;
    best.t = t;
    best.surface = static_cast<int>(i);
  }
  if (!best.hit()) {
    best.t = std::numeric_limits<double>::infinity();
    return best;
  }
  best.point_in_world = origin + best.t * direction;
  if (best.surface == RayHit::kFloor) {
    best.point_in_world.z() = 0;
    best.normal_in_world = Eigen::Vector3d::UnitZ();
    best.surface_uv = best.point_in_world.head<2>();
  } else {
    const Wall& wall = walls_[best.surface];
    const Eigen::Vector2d e = wall.b - wall.a;
    const double length = e.norm();
    Eigen::Vector3d normal(-e.y() / length, e.x() / length, 0);
    if (normal.dot(direction) > 0) normal = -normal;
    best.normal_in_world = normal;
    best.surface_uv = Eigen::Vector2d(
        (best.point_in_world.head<2>() - wall.a).dot(e) / length,
        best.point_in_world.z());
  }
  return best;
}

bool World::Occluded(const Eigen::Vector3d& from,
                     const Eigen::Vector3d& to) const {
  const Eigen::Vector3d direction = to - from;
  const double length = direction.norm();
  if (length < 1e-9) return false;
  // Walls only: stop a little short of the target so it does not occlude
  // itself.
  const Eigen::Vector2d o2 = from.head<2>();
  const Eigen::Vector2d d2 = direction.head<2>();
  const double max_t = 1.0 - 1e-4 / length;
  for (const Wall& wall : walls_) {
    const Eigen::Vector2d e = wall.b - wall.a;
    const double denominator = Cross(d2, e);
    if (std::abs(denominator) < 1e-12) continue;
    const Eigen::Vector2d w = wall.a - o2;
    const double t = Cross(w, e) / denominator;
    if (t <= 1e-9 || t >= max_t) continue;
    const double s = Cross(w, d2) / denominator;
    if (s < 0 || s > 1) continue;
    const double z = from.z() + t * direction.z();
    if (z < 0 || z > wall.height_meters) continue;
    return true;
  }
  return false;
}

std::vector<Eigen::Vector4d> World::WallSegments() const {
  std::vector<Eigen::Vector4d> segments;
  segments.reserve(walls_.size());
  for (const Wall& wall : walls_) {
    segments.emplace_back(wall.a.x(), wall.a.y(), wall.b.x(), wall.b.y());
  }
  return segments;
}

Eigen::Vector3d World::Albedo(const RayHit& hit, uint64_t seed) const {
  if (!hit.hit()) return Eigen::Vector3d::Zero();
  const Material& material = hit.surface == RayHit::kFloor
                                 ? floor_material_
                                 : materials_[walls_[hit.surface].material];
  Eigen::Vector3d albedo = material.albedo_bgr;
  const double u = hit.surface_uv.x(), v = hit.surface_uv.y();
  for (const Material::Patch& patch : material.patches) {
    if (u >= patch.s_min && u <= patch.s_max && v >= patch.z_min &&
        v <= patch.z_max) {
      albedo = patch.albedo_bgr;
    }
  }
  const uint64_t key =
      HashCombine(seed, static_cast<uint64_t>(hit.surface + 16));
  const double scale = material.texture_scale_meters;
  const double noise =
      0.55 * ValueNoise(key, u / scale, v / scale) +
      0.30 * ValueNoise(key + 1, 3.1 * u / scale, 3.1 * v / scale) +
      0.15 * ValueNoise(key + 2, 9.7 * u / scale, 9.7 * v / scale);
  const double factor = std::max(0.0, 1.0 + material.texture_contrast * noise);
  return albedo * factor;
}

}  // namespace stripeslam
