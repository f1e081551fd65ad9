#pragma once

#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/pinhole_camera.h"
#include "frontend/geometry/rigid3.h"
#include "simulation/world.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace stripeslam {

struct RenderOptions {
  double light_level = 150;      // DN on an albedo-1 surface facing the camera
  double background_level = 18;  // DN where a ray meets nothing
  // The stripe's Gaussian profile across the line, in pixels (sigma; the
  // full width at half maximum is 2.35 sigma).
  double stripe_sigma_pixels = 1.0;
  // DN the laser adds at the stripe centre on an albedo-1 surface 0.5 m
  // from the emitter, facing it.
  double laser_power = 520;
  double laser_fan_half_angle_radians = 1.05;  // 60 degrees each side
  double speckle = 0.25;      // relative std of the stripe per pixel
  double sensor_noise = 2.0;  // DN std per channel
};

// Per-pixel ray caster: each pixel is undistorted once into a ray table;
// a frame casts those rays against the world, shades the surfaces, and adds
// the laser stripe from the distance of each surface point to the true
// laser plane.
class Renderer {
 public:
  Renderer(const PinholeCamera& camera,
           const World& world,
           const RenderOptions& options,
           uint64_t texture_seed);

  // Renders one image: the average of one sub-frame per pose (poses across
  // the exposure; one pose means no motion blur), then speckle and sensor
  // noise seeded by `noise_seed`. `plane_in_camera` null = laser off.
  cv::Mat Render(const std::vector<Rigid3d>& world_from_camera,
                 const LaserPlaned* plane_in_camera,
                 uint64_t noise_seed) const;

  const PinholeCamera& camera() const { return camera_; }
  // Unit ray of pixel (u, v) in cam0 (the table the renderer casts).
  const Eigen::Vector3d& PixelRay(int u, int v) const {
    return rays_[static_cast<size_t>(v) * camera_.width + u];
  }

 private:
  // Adds one sub-frame into `accumulator` (3 floats per pixel, BGR).
  void RenderSubframe(const Rigid3d& world_from_camera,
                      const LaserPlaned* plane_in_camera,
                      uint64_t noise_seed,
                      std::vector<float>* accumulator) const;

  PinholeCamera camera_;
  const World& world_;
  RenderOptions options_;
  uint64_t texture_seed_;
  std::vector<Eigen::Vector3d> rays_;
};

// The stripe's profile per pixel from per-pixel samples of the signed
// distance to the laser plane: exp(-(D / (sigma * |grad D|))^2 / 2), with
// the gradient in metres per pixel taken by one-sided differences within
// the same surface (so depth edges do not smear the line). Pixels whose
// `surface` is kNothing get 0. Shared by the world and board renderers.
void StripeProfile(const std::vector<double>& plane_distance,
                   const std::vector<int>& surface,
                   int width,
                   int height,
                   double sigma_pixels,
                   std::vector<float>* profile);

// Adds the laser's light to a linear BGR value (float DN), with the red
// channel's saturation blooming into green and blue (pink on bright
// surfaces, red on dark ones).
void AddLaserLight(const Eigen::Vector3d& albedo_bgr,
                   double laser_dn,
                   float* bgr);

// Quantizes an accumulated float image (with Gaussian sensor noise) to
// 8-bit BGR.
cv::Mat QuantizeImage(const std::vector<float>& bgr,
                      int width,
                      int height,
                      double noise_std,
                      uint64_t noise_seed);

// Builds the ray table of a camera (pixel centres at integer coordinates).
std::vector<Eigen::Vector3d> MakeRayTable(const PinholeCamera& camera);

}  // namespace stripeslam
