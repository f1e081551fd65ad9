#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace stripeslam {

// How a surface looks: a base colour (linear reflectance per channel, BGR
// order like the images) modulated by a seeded procedural texture.
struct Material {
  Eigen::Vector3d albedo_bgr = Eigen::Vector3d::Constant(0.6);
  double texture_contrast = 0.25;      // relative amplitude of the texture
  double texture_scale_meters = 0.05;  // size of the coarsest texture blob
  // Optional red rectangles painted on a wall (distractors): in wall
  // coordinates (metres along the wall from its first end, height).
  struct Patch {
    double s_min = 0, s_max = 0, z_min = 0, z_max = 0;
    Eigen::Vector3d albedo_bgr = Eigen::Vector3d(0.05, 0.05, 0.7);
  };
  std::vector<Patch> patches;
};

// A vertical wall: the segment a -> b on the floor, from z = 0 to height.
// Box faces are walls too.
struct Wall {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  double height_meters = 0.3;
  int material = 0;  // index into World::materials()
};

// Where a ray first meets the world.
struct RayHit {
  static constexpr int kFloor = -1;
  static constexpr int kNothing = -2;
  int surface = kNothing;  // wall index, kFloor, or kNothing
  double t = std::numeric_limits<double>::infinity();  // ray parameter [m]
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_in_world = Eigen::Vector3d::UnitZ();  // facing ray
  // Surface coordinates for texturing: (metres along the wall, height) for
  // walls, (x, y) for the floor.
  Eigen::Vector2d surface_uv = Eigen::Vector2d::Zero();

  bool hit() const { return surface != kNothing; }
};

// The simulated world: an infinite floor at z = 0 and vertical walls.
class World {
 public:
  World();

  // Adds a material and returns its index (0 is the default wall material).
  int AddMaterial(const Material& material);
  void AddWall(const Eigen::Vector2d& a,
               const Eigen::Vector2d& b,
               double height_meters,
               int material = 0);
  // A polyline of walls through the points (closed adds the last-to-first).
  void AddPolyline(const std::vector<Eigen::Vector2d>& points,
                   bool closed,
                   double height_meters,
                   int material = 0);
  // A box (rectangular obstacle) as four walls.
  void AddBox(const Eigen::Vector2d& center,
              const Eigen::Vector2d& size,
              double yaw_radians,
              double height_meters,
              int material = 0);

  const std::vector<Wall>& walls() const { return walls_; }
  std::vector<Wall>* mutable_walls() { return &walls_; }
  const std::vector<Material>& materials() const { return materials_; }
  std::vector<Material>* mutable_materials() { return &materials_; }
  Material& floor_material() { return floor_material_; }
  const Material& floor_material() const { return floor_material_; }

  // The first surface hit by origin + t * direction, t in (min_t, max_t).
  // `direction` need not be unit length; t is in its units.
  RayHit RayCast(const Eigen::Vector3d& origin_in_world,
                 const Eigen::Vector3d& direction_in_world,
                 double min_t = 1e-9,
                 double max_t = std::numeric_limits<double>::infinity()) const;

  // True when a wall blocks the straight line from `from` to `to` (the
  // floor does not count: both ends are above or on it).
  bool Occluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  // Every wall as x1, y1, x2, y2 (the groundtruth/walls.csv rows).
  std::vector<Eigen::Vector4d> WallSegments() const;

  // Reflectance at a hit (BGR), texture included, deterministic in `seed`.
  Eigen::Vector3d Albedo(const RayHit& hit, uint64_t seed) const;

 private:
  std::vector<Wall> walls_;
  std::vector<Material> materials_;
  Material floor_material_;
};

}  // namespace stripeslam
